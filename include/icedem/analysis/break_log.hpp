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
#include <utility>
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
  /// A new item in a set of its own; returns its index.
  std::size_t add() {
    parent.push_back(parent.size());
    return parent.size() - 1;
  }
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

/// Cracks grown while a run goes on. Tensile breaks come in batches (one per scan of the break
/// log: any order within a batch, none earlier than the batches before), are linked by distance
/// and time in the drifting ice (BreakLogFrame) and joined into cracks; each crack keeps its
/// horizontal bounding box in the ice's frame as it grows. crack_clusters is this tracker fed the
/// whole log at once, so a run's cracks and the summary's are one rule.
class CrackTracker {
 public:
  /// min_extent: a crack counts for rearmost() once its bounding box's diagonal reaches it, m.
  /// Throws std::invalid_argument for a link distance or time that is not positive.
  explicit CrackTracker(BreakLogFrame frame, double min_extent = std::numeric_limits<double>::infinity())
      : f_(std::move(frame)), min_extent_(min_extent) {
    if (!(f_.link_distance > 0) || !(f_.link_time > 0))
      throw std::invalid_argument("break log: link_distance and link_time must be in (0, inf), got " +
                                  std::to_string(f_.link_distance) + " m and " + std::to_string(f_.link_time) + " s");
  }

  /// Adds one batch; its shear breaks are ignored. Throws std::invalid_argument for a break
  /// earlier than a break of an earlier batch.
  void add(std::vector<BreakRecord> batch) {
    std::erase_if(batch, [](const BreakRecord& r) { return r.mode != 1; });
    std::stable_sort(batch.begin(), batch.end(), [](const BreakRecord& p, const BreakRecord& q) { return p.t < q.t; });
    if (!batch.empty() && !b_.empty() && batch.front().t < b_.back().t)
      throw std::invalid_argument("break log: a break at t = " + std::to_string(batch.front().t) +
                                  " s comes after one at t = " + std::to_string(b_.back().t) + " s");
    const double d2 = f_.link_distance * f_.link_distance;
    for (const auto& r : batch) {
      const std::size_t k = sets_.add();
      b_.push_back(r);
      xi_.push_back(r.x - f_.drift(r.t));
      box_.push_back({xi_[k], xi_[k], r.y, r.y});
      while (r.t - b_[first_].t > f_.link_time) ++first_;
      for (std::size_t j = first_; j < k; ++j) {
        const double dx = xi_[k] - xi_[j], dy = r.y - b_[j].y;
        if (dx * dx + dy * dy < d2) join(j, k);
      }
      const Box& c = box_[sets_.find(k)];
      if (std::hypot(c.x_hi - c.x_lo, c.y_hi - c.y_lo) >= min_extent_) rearmost_ = std::min(rearmost_, c.x_lo);
    }
  }

  std::size_t size() const { return b_.size(); }                    ///< tensile breaks so far
  const BreakRecord& record(std::size_t k) const { return b_[k]; }  ///< in time order
  double ice_x(std::size_t k) const { return xi_[k]; }              ///< x - drift at its time, m
  /// The crack of break k: the index of its first break (the smallest of the crack's).
  std::size_t crack_of(std::size_t k) { return sets_.find(k); }
  /// The smallest ice-frame x (x - drift) reached by a crack whose bounding-box diagonal is at
  /// least min_extent, m; +inf while there is none.
  double rearmost() const { return rearmost_; }

 private:
  struct Box {
    double x_lo, x_hi, y_lo, y_hi;
  };
  void join(std::size_t a, std::size_t b) {
    a = sets_.find(a);
    b = sets_.find(b);
    if (a == b) return;
    sets_.join(a, b);
    Box& into = box_[std::min(a, b)];
    const Box& from = box_[std::max(a, b)];
    into = {std::min(into.x_lo, from.x_lo), std::max(into.x_hi, from.x_hi), std::min(into.y_lo, from.y_lo),
            std::max(into.y_hi, from.y_hi)};
  }
  BreakLogFrame f_;
  double min_extent_;
  std::vector<BreakRecord> b_;
  std::vector<double> xi_;
  std::vector<Box> box_;  // valid at each crack's root
  icedem::detail::DisjointSets sets_{0};
  std::size_t first_ = 0;  // oldest break still within link_time of the newest
  double rearmost_ = std::numeric_limits<double>::infinity();
};

/// The cracks of a break log, in order of their first break. Throws std::invalid_argument for
/// a link distance or time that is not positive.
inline std::vector<Crack> crack_clusters(const std::vector<BreakRecord>& log, const BreakLogFrame& f) {
  CrackTracker tracker(f);
  tracker.add(log);
  const std::size_t n = tracker.size();
  std::vector<BreakRecord> b(n);
  std::vector<double> xi(n);
  for (std::size_t k = 0; k < n; ++k) {
    b[k] = tracker.record(k);
    xi[k] = tracker.ice_x(k);
  }
  std::vector<std::vector<std::size_t>> members;
  std::vector<std::size_t> slot(n, n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t root = tracker.crack_of(k);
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

/// A load event: a peak of the load record and the tensile breaks that end it.
struct LoadEvent {
  double t_peak = 0, peak = 0;  ///< s, unit of the load
  double t_end = 0;             ///< the load back below its mean (or the record's end), s
  std::size_t breaks = 0;       ///< tensile breaks of the event, away from the boundaries
  bool found = false;           ///< breaks > 0
  /// The 0.9 quantile of those breaks' distances from the structure's waterline circle, m: the
  /// far end of the cracks that cut the piece off (the circumferential crack, or the radial
  /// cracks that run out to it), robust to a stray break elsewhere.
  double breaking_length = 0;
};

/// The load events of the record (t, load): each peak (peak_indices: above mean + k std_dev,
/// one per excursion above the mean), and its own breaks: the tensile breaks from one link time
/// before the peak (the cracks start as the load nears its peak) to the moment the load falls
/// back below its mean (the piece is off), not within the boundary margin of a side or the rear
/// (those are the domain's, not the structure's). Each event is measured on its own breaks: a
/// crack cluster of the whole log merges, in a sheet that breaks up, the rubble of many events
/// into one, and the first break of the cluster says nothing of the event.
inline std::vector<LoadEvent> load_events(const std::vector<double>& t, const std::vector<double>& load,
                                          const std::vector<BreakRecord>& breaks, const BreakLogFrame& f, double k) {
  if (t.size() != load.size()) throw std::invalid_argument("load_events: t and load differ in length");
  std::vector<LoadEvent> out;
  if (load.empty()) return out;
  const auto s = load_statistics(load, k);
  for (const std::size_t p : peak_indices(load, s.mean, s.threshold)) {
    LoadEvent e;
    e.t_peak = t[p];
    e.peak = load[p];
    std::size_t q = p;
    while (q + 1 < load.size() && !(load[q] < s.mean)) ++q;
    e.t_end = t[q];
    std::vector<double> dist;
    for (const auto& b : breaks) {
      if (b.mode != 1 || b.t < e.t_peak - f.link_time || b.t > e.t_end) continue;
      const bool side = std::abs(b.y) >= f.half_width - f.boundary_margin;
      const bool rear = b.x <= f.rear(b.t) + f.boundary_margin;
      if (side || rear) continue;
      dist.push_back(std::hypot(b.x, b.y) - f.structure_radius);
    }
    e.breaks = dist.size();
    e.found = !dist.empty();
    if (e.found) e.breaking_length = quantile(dist, 0.9);
    out.push_back(e);
  }
  return out;
}

}  // namespace icedem::analysis
