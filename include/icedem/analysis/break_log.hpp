// SPDX-License-Identifier: MIT
// Host-only analysis of a break log: cracks as clusters of tensile breaks, their length,
// direction and distance from the structure, whether one reaches a boundary, and the breaking
// length of each load event.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/analysis/statistics.hpp"
#include "icedem/math/constants.hpp"

namespace icedem::analysis {

/// One bond break as breaks.csv records it: time (s), bond centre (m), mode 1 tension, 2 shear.
struct BreakRecord {
  double t = 0, x = 0, y = 0, z = 0;
  int mode = 0;
};

/// Where the breaks happened: the drifting ice, the structure at the origin, the domain.
struct BreakLogFrame {
  /// Drift of the ice along +x by time t, m: a crack is fixed in the ice, at x - drift(t).
  std::function<double(double)> drift = [](double) { return 0.0; };
  double link_distance = 0;     ///< tensile breaks closer than this in the ice, m ...
  double link_time = 0;         ///< ... and closer in time than this belong to one crack, s
  double structure_radius = 0;  ///< waterline radius of the structure on the z axis, m
  double half_width = std::numeric_limits<double>::infinity();  ///< the sides lie at |y| = this, m
  /// World x of the domain's rear boundary at time t, m (-inf: none).
  std::function<double(double)> rear = [](double) { return -std::numeric_limits<double>::infinity(); };
  double boundary_margin = 0;  ///< a crack within this of a side or the rear reaches it, m
};

/// A crack: tensile breaks linked by distance and time (BreakLogFrame), in the ice's frame.
struct Crack {
  std::size_t breaks = 0;
  double t_first = 0, t_last = 0;  ///< s
  /// Extent along its principal direction (the larger eigenvector of the scatter of its points
  /// in the horizontal plane), plus one link distance for the end breaks' own share, m.
  double length = 0;
  double direction = 0;  ///< of the principal direction from +x, deg in [0, 180)
  /// Distance of its breaks from the structure's waterline circle (world, at break time), m.
  double distance_min = 0, distance_median = 0, distance_max = 0;
  bool reaches_boundary = false;  ///< a break within boundary_margin of a side or the rear
};

}  // namespace icedem::analysis

namespace icedem::detail {
/// Union-find over n items (path halving).
struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), std::size_t{0}); }
  std::size_t find(std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  // The smaller root wins: the partition, and its numbering, do not depend on the link order.
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};
}  // namespace icedem::detail

namespace icedem::analysis {

/// The cracks of a break log, in order of their first break. Throws std::invalid_argument for
/// a link distance or time that is not positive.
inline std::vector<Crack> crack_clusters(const std::vector<BreakRecord>& log, const BreakLogFrame& f) {
  if (!(f.link_distance > 0) || !(f.link_time > 0))
    throw std::invalid_argument("crack_clusters: link_distance and link_time must be in (0, inf), got " +
                                std::to_string(f.link_distance) + " m and " + std::to_string(f.link_time) + " s");
  std::vector<BreakRecord> b;
  for (const auto& r : log)
    if (r.mode == 1) b.push_back(r);
  std::stable_sort(b.begin(), b.end(), [](const BreakRecord& p, const BreakRecord& q) { return p.t < q.t; });
  const std::size_t n = b.size();
  std::vector<double> xi(n);
  for (std::size_t k = 0; k < n; ++k) xi[k] = b[k].x - f.drift(b[k].t);
  icedem::detail::DisjointSets sets(n);
  const double d2 = f.link_distance * f.link_distance;
  std::size_t first = 0;  // oldest break still within link_time of break k
  for (std::size_t k = 0; k < n; ++k) {
    while (b[k].t - b[first].t > f.link_time) ++first;
    for (std::size_t j = first; j < k; ++j) {
      const double dx = xi[k] - xi[j], dy = b[k].y - b[j].y;
      if (dx * dx + dy * dy < d2) sets.join(j, k);
    }
  }
  std::vector<std::vector<std::size_t>> members;
  std::vector<std::size_t> slot(n, n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t root = sets.find(k);
    if (slot[root] == n) {
      slot[root] = members.size();
      members.emplace_back();
    }
    members[slot[root]].push_back(k);
  }
  std::vector<Crack> out;
  for (const auto& m : members) {
    Crack c;
    c.breaks = m.size();
    c.t_first = b[m.front()].t;
    c.t_last = b[m.back()].t;
    double mx = 0, my = 0;
    for (const std::size_t k : m) {
      mx += xi[k];
      my += b[k].y;
    }
    mx /= double(m.size());
    my /= double(m.size());
    double sxx = 0, sxy = 0, syy = 0;
    std::vector<double> dist;
    for (const std::size_t k : m) {
      const double dx = xi[k] - mx, dy = b[k].y - my;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
      dist.push_back(std::hypot(b[k].x, b[k].y) - f.structure_radius);
      const bool side = std::abs(b[k].y) >= f.half_width - f.boundary_margin;
      const bool rear = b[k].x <= f.rear(b[k].t) + f.boundary_margin;
      c.reaches_boundary = c.reaches_boundary || side || rear;
    }
    // Principal axis of the 2 x 2 scatter: angle 1/2 atan2(2 sxy, sxx - syy).
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const double ux = std::cos(angle), uy = std::sin(angle);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const std::size_t k : m) {
      const double s = (xi[k] - mx) * ux + (b[k].y - my) * uy;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    c.length = hi - lo + f.link_distance;
    c.direction = std::fmod(angle * 180 / math::pi<double> + 180, 180);
    c.distance_min = *std::min_element(dist.begin(), dist.end());
    c.distance_max = *std::max_element(dist.begin(), dist.end());
    c.distance_median = quantile(dist, 0.5);
    out.push_back(c);
  }
  return out;
}

/// A load event: a peak of the load record and the crack that ended it.
struct LoadEvent {
  double t_peak = 0, peak = 0;  ///< s, unit of the load
  bool found = false;           ///< a crack began within the window of the peak
  double breaking_length = 0;   ///< median distance of that crack from the structure, m
  std::size_t crack = 0;        ///< its index in the crack list
};

/// The load events of the record (t, load): each peak (peak_indices: above mean + k std_dev,
/// one per excursion above the mean), and the crack that ends it: of the cracks whose first
/// break lies within `window` of the peak, the one with the most breaks (the ice fails and
/// the load drops; a flexural crack forms across the loaded width in one burst).
inline std::vector<LoadEvent> load_events(const std::vector<double>& t, const std::vector<double>& load,
                                          const std::vector<Crack>& cracks, double k, double window) {
  if (t.size() != load.size()) throw std::invalid_argument("load_events: t and load differ in length");
  std::vector<LoadEvent> out;
  if (load.empty()) return out;
  const auto s = load_statistics(load, k);
  for (const std::size_t p : peak_indices(load, s.mean, s.threshold)) {
    LoadEvent e;
    e.t_peak = t[p];
    e.peak = load[p];
    std::size_t most = 0;
    for (std::size_t c = 0; c < cracks.size(); ++c)
      if (std::abs(cracks[c].t_first - e.t_peak) <= window && cracks[c].breaks > most) {
        most = cracks[c].breaks;
        e.found = true;
        e.crack = c;
        e.breaking_length = cracks[c].distance_median;
      }
    out.push_back(e);
  }
  return out;
}

}  // namespace icedem::analysis
