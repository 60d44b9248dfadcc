// SPDX-License-Identifier: MIT
// Narrow phase of dilated polyhedra: against a brute-force core distance, canonical stacks, keys, swaps, the cap.
#include "support/doctest_config.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "icedem/contact/linear_spring_dashpot.hpp"
#include "icedem/geometry/convex_core.hpp"
#include "icedem/geometry/core_table.hpp"
#include "icedem/math/quat_ops.hpp"
#include "icedem/shapes/polyhedron_contact.hpp"
#include "icedem/shapes/polyhedron_wall.hpp"

namespace {

namespace geo = icedem::geometry;
namespace sh = icedem::shapes;
using icedem::Index;
using V3 = icedem::math::Vec3<double>;
using Q = icedem::math::Quat<double>;
using Pose = sh::Pose<double>;
using sh::FeaturePair;

static_assert(geo::core_table_max_features == sh::polyhedron_max_features);

/// A core, its packed arrays and its size (largest |vertex| about its body origin, m).
struct Body {
  geo::CoreTable table;
  double size = 0.0;
  explicit Body(const geo::ConvexCore& core) : table(geo::pack_core(core)) {
    for (const auto& v : table.vertices) size = std::max(size, norm(v));
  }
  sh::CoreView<double> view() const {
    const auto& t = table;
    return {t.vertices.data(),
            static_cast<Index>(t.vertices.size()),
            t.face_normals.data(),
            t.face_offsets.data(),
            static_cast<Index>(t.face_offsets.size()),
            t.face_begin.data(),
            t.face_vertices.data(),
            t.edge_a.data(),
            t.edge_b.data(),
            t.edge_left.data(),
            t.edge_right.data(),
            static_cast<Index>(t.edge_a.size())};
  }
};

/// One emitted point.
struct Hit {
  unsigned key;
  icedem::contact::ContactGeometry<double> g;
  V3 point;
};
struct Result {
  sh::PolyhedronContactStatus<double> status;
  std::vector<Hit> hits;
};

template <int K = 16>
Result contacts(const Body& a, const Pose& pa, double ra, const Body& b, const Pose& pb, double rb) {
  Result out;
  out.status =
      sh::polyhedron_contacts<K>(a.view(), pa, ra, b.view(), pb, rb, 1.0,
                                 [&](unsigned key, const icedem::contact::ContactGeometry<double>& g, const V3& p) {
                                   out.hits.push_back({key, g, p});
                                 });
  return out;
}

geo::ConvexCore box(double hx, double hy, double hz) {
  std::vector<V3> p;
  for (int k = 0; k < 8; ++k) p.push_back({k & 1 ? hx : -hx, k & 2 ? hy : -hy, k & 4 ? hz : -hz});
  return geo::convex_hull(p);
}

/// Prism of height h over a convex polygon in the xy plane, centred on z = 0.
geo::ConvexCore prism(const std::vector<std::pair<double, double>>& poly, double h) {
  std::vector<V3> p;
  for (const auto& [x, y] : poly) {
    p.push_back({x, y, -h / 2});
    p.push_back({x, y, h / 2});
  }
  return geo::convex_hull(p);
}

/// Hexagonal prism of circumradius R, corners at angles phase + k pi/3.
geo::ConvexCore hex_prism(double R, double h, double phase) {
  std::vector<std::pair<double, double>> poly;
  for (int k = 0; k < 6; ++k) {
    const double t = phase + k * icedem::math::pi<double> / 3;
    poly.emplace_back(R * std::cos(t), R * std::sin(t));
  }
  return prism(poly, h);
}

V3 world(const Pose& p, const V3& v) { return p.x + icedem::math::rotate(p.q, v); }

// ---- Reference: the core distance by brute force, independent of the Voronoi tests ----------------------------

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 2005, sec. 5.1.5).
V3 closest_on_triangle(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const V3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double den = 1 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

/// Closest points of segments p1q1 and p2q2, clamped (Ericson 2005, sec. 5.1.9, ClosestPtSegmentSegment).
void closest_segments(const V3& p1, const V3& q1, const V3& p2, const V3& q2, V3& c1, V3& c2) {
  const V3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r), c = dot(d1, r), b = dot(d1, d2);
  const double denom = a * e - b * b;
  auto clamp01 = [](double x) { return std::min(1.0, std::max(0.0, x)); };
  double s = denom != 0 ? clamp01((b * f - c * e) / denom) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = clamp01(-c / a);
  } else if (t > 1) {
    t = 1;
    s = clamp01((b - c) / a);
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

/// A candidate closest pair of the reference: distance and the points on a and b.
struct RefPair {
  double d;
  V3 pa, pb;
};

/// Every vertex against every triangle of the other's fan-triangulated faces, and every edge against every edge:
/// for disjoint convex polytopes the distance is attained by one of these (a closest pair has a vertex, or lies
/// on two edges). No Voronoi test.
std::vector<RefPair> reference_pairs(const Body& a, const Pose& pa, const Body& b, const Pose& pb) {
  std::vector<RefPair> out;
  auto wv = [](const Body& s, const Pose& p) {
    std::vector<V3> w;
    for (const auto& v : s.table.vertices) w.push_back(world(p, v));
    return w;
  };
  const std::vector<V3> va = wv(a, pa), vb = wv(b, pb);
  auto vertex_triangles = [&](const std::vector<V3>& pts, const Body& s, const std::vector<V3>& sv, bool pts_on_a) {
    const auto& t = s.table;
    for (std::size_t f = 0; f + 1 < t.face_begin.size(); ++f) {
      for (Index k = t.face_begin[f] + 1; k + 1 < t.face_begin[f + 1]; ++k) {
        const V3 A = sv[t.face_vertices[t.face_begin[f]]], B = sv[t.face_vertices[k]], C = sv[t.face_vertices[k + 1]];
        for (const V3& p : pts) {
          const V3 q = closest_on_triangle(p, A, B, C);
          out.push_back(pts_on_a ? RefPair{norm(q - p), p, q} : RefPair{norm(q - p), q, p});
        }
      }
    }
  };
  vertex_triangles(va, b, vb, true);
  vertex_triangles(vb, a, va, false);
  for (std::size_t i = 0; i < a.table.edge_a.size(); ++i) {
    for (std::size_t j = 0; j < b.table.edge_a.size(); ++j) {
      V3 c1, c2;
      closest_segments(va[a.table.edge_a[i]], va[a.table.edge_b[i]], vb[b.table.edge_a[j]], vb[b.table.edge_b[j]], c1,
                       c2);
      out.push_back({norm(c2 - c1), c1, c2});
    }
  }
  return out;
}

double reference_distance(const Body& a, const Pose& pa, const Body& b, const Pose& pb) {
  double d = 1e300;
  for (const auto& r : reference_pairs(a, pa, b, pb)) d = std::min(d, r.d);
  return d;
}

Q random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return icedem::math::normalized(Q{g(rng), g(rng), g(rng), g(rng)});
}

V3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return normalized_or_zero(V3{g(rng), g(rng), g(rng)});
}

/// A random core: a tetrahedron, a box, a prism over a triangle or a quadrilateral, or (1 in 8) a hexagonal prism,
/// of size about 1 m.
geo::ConvexCore random_core(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int kind = static_cast<int>(u(rng) * 8);
  if (kind < 2) {
    for (;;) {
      std::vector<V3> p;
      for (int k = 0; k < 4; ++k) p.push_back(random_unit(rng) * (0.5 + 0.5 * u(rng)));
      if (std::abs(dot(p[1] - p[0], cross(p[2] - p[0], p[3] - p[0]))) > 0.1) return geo::convex_hull(p);
    }
  }
  if (kind < 4) return box(0.2 + 0.8 * u(rng), 0.2 + 0.8 * u(rng), 0.2 + 0.8 * u(rng));
  if (kind == 7) return hex_prism(0.4 + 0.6 * u(rng), 0.2 + 0.8 * u(rng), u(rng));
  const int n = kind < 6 ? 3 : 4;
  std::vector<std::pair<double, double>> poly;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * icedem::math::pi<double> * (k + 0.8 * u(rng)) / n, r = 0.5 + 0.5 * u(rng);
    poly.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return prism(poly, 0.2 + 0.8 * u(rng));
}

/// Checks that the swapped call (b, a) gives the swapped keys, the same points, overlaps and distance bit for bit
/// and the normals exactly negated; returns the number of points compared.
int check_swap(const Body& a, const Pose& pa, double ra, const Body& b, const Pose& pb, double rb, const Result& ab) {
  const Result ba = contacts(b, pb, rb, a, pa, ra);
  CHECK(ba.status.emitted == ab.status.emitted);
  CHECK(ba.status.intersecting == ab.status.intersecting);
  CHECK(std::memcmp(&ba.status.distance, &ab.status.distance, sizeof(double)) == 0);
  int n = 0;
  for (const Hit& h : ab.hits) {
    const unsigned k = sh::polyhedron_swapped_key(h.key);
    const auto it = std::find_if(ba.hits.begin(), ba.hits.end(), [&](const Hit& o) { return o.key == k; });
    REQUIRE(it != ba.hits.end());
    // Exactly negated: == per component (a zero component may come back as -0 for +0: the same value).
    CHECK((-it->g.normal.x == h.g.normal.x && -it->g.normal.y == h.g.normal.y && -it->g.normal.z == h.g.normal.z));
    CHECK(std::memcmp(&it->point, &h.point, sizeof(V3)) == 0);
    CHECK(std::memcmp(&it->g.overlap, &h.g.overlap, sizeof(double)) == 0);
    ++n;
  }
  return n;
}

/// Sum of the normal forces (N) that a linear spring of stiffness kn (N/m, no damping, no motion) puts on a, as
/// a vector.
V3 spring_force_on_a(const Result& r, double kn) {
  icedem::contact::LinearSpringDashpot<double> law;
  icedem::contact::LinearSpringDashpotPair<double> pm{};
  pm.kn_linear = kn;
  pm.kt_ratio = 1.0;
  V3 f{};
  for (const Hit& h : r.hits) {
    icedem::contact::TangentialHistory<double> hist{};
    f += law(pm, h.g, {}, hist, 1e-4).force;
  }
  return f;
}

Q about(const V3& axis, double angle) { return icedem::math::from_rotation_vector(normalized_or_zero(axis) * angle); }

/// A cube's rotation that turns its corner (1, 1, 1) straight down.
Q corner_down() {
  const V3 from = normalized_or_zero(V3{1, 1, 1}), to{0, 0, -1};
  return about(cross(from, to), std::acos(dot(from, to)));
}

}  // namespace

namespace {
/// A random point, segment or flat convex polygon (triangle to hexagon) of size about 1 m: with a radius, a
/// sphere, a capsule or a rounded plate.
geo::ConvexCore random_degenerate_core(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int kind = static_cast<int>(u(rng) * 3);
  if (kind == 0) return geo::make_degenerate_core({random_unit(rng) * (0.3 * u(rng))});
  if (kind == 1) return geo::make_degenerate_core({random_unit(rng) * (0.2 + 0.8 * u(rng)), random_unit(rng)});
  const int n = 3 + static_cast<int>(u(rng) * 4);
  const V3 e1 = random_unit(rng), e2 = normalized_or_zero(cross(e1, random_unit(rng)));
  const double r = 0.3 + 0.7 * u(rng);  // on a circle: strictly convex
  std::vector<V3> p;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * icedem::math::pi<double> * (k + 0.8 * u(rng)) / n;
    p.push_back(r * std::cos(t) * e1 + r * std::sin(t) * e2);
  }
  return geo::make_degenerate_core(p);
}

/// The random-pair check against the brute-force reference (the tolerances of the first test case below); a is
/// a degenerate core when degenerate_a.
void random_pairs_check(int pairs, bool degenerate_a, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int touching = 0, unique = 0, total_points = 0, swaps = 0, max_points = 0, dropped = 0;
  double max_dist_err = 0.0, max_min_err = 0.0, max_angle = 0.0;
  double contact_seconds = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < pairs; ++n) {
    const Body a(degenerate_a ? random_degenerate_core(rng) : random_core(rng)), b(random_core(rng));
    const double ra = 0.01 + 0.2 * u(rng), rb = 0.01 + 0.2 * u(rng), reach = ra + rb;
    const Pose pa{{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}, random_rotation(rng)};
    Pose pb{{}, random_rotation(rng)};
    const V3 dir = random_unit(rng);
    const double target = (0.1 + 1.9 * u(rng)) * reach;
    // Along dir the core distance is convex and 1-Lipschitz, so s -= d(s) - target from beyond the bounding
    // spheres stays on the far side and approaches the target.
    double s = a.size + b.size + target;
    for (int it = 0; it < 5; ++it) {
      pb.x = pa.x + s * dir;
      s -= reference_distance(a, pa, b, pb) - target;
    }
    pb.x = pa.x + s * dir;
    const auto ref = reference_pairs(a, pa, b, pb);
    const auto best =
        *std::min_element(ref.begin(), ref.end(), [](const RefPair& x, const RefPair& y) { return x.d < y.d; });
    const double L = std::max(a.size, b.size);
    const auto c0 = std::chrono::steady_clock::now();
    const Result r = contacts(a, pa, ra, b, pb, rb);
    contact_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    REQUIRE_FALSE(r.status.intersecting);
    max_dist_err = std::max(max_dist_err, std::abs(r.status.distance - best.d) / L);
    CHECK(std::abs(r.status.distance - best.d) <= 1e-12 * L);
    if (std::abs(best.d - reach) > 1e-12 * L) CHECK((r.status.emitted > 0) == (best.d < reach));
    CHECK(r.status.emitted == static_cast<int>(r.hits.size()));
    dropped += r.status.dropped;
    max_points = std::max(max_points, r.status.emitted);
    total_points += r.status.emitted;
    for (std::size_t k = 0; k < r.hits.size(); ++k) {
      const Hit& h = r.hits[k];
      if (k > 0) CHECK(h.key > r.hits[k - 1].key);
      CHECK(std::abs(norm(h.g.normal) - 1.0) < 1e-14);
      CHECK(h.g.overlap > 0.0);
      CHECK(h.g.overlap <= reach);
      CHECK(h.g.radius == doctest::Approx(ra * rb / reach).epsilon(1e-15));
    }
    if (best.d < reach) {
      ++touching;
      REQUIRE(!r.hits.empty());
      const auto deepest = *std::max_element(r.hits.begin(), r.hits.end(),
                                             [](const Hit& x, const Hit& y) { return x.g.overlap < y.g.overlap; });
      const double emitted_min = reach - deepest.g.overlap;
      max_min_err = std::max(max_min_err, std::abs(emitted_min - best.d) / L);
      CHECK(std::abs(emitted_min - best.d) <= 1e-12 * L);
      bool is_unique = true;
      for (const auto& q : ref) {
        if (q.d <= best.d + 1e-9 && norm(q.pa - best.pa) + norm(q.pb - best.pb) > 1e-7) is_unique = false;
      }
      if (is_unique) {
        ++unique;
        const V3 want = (best.pb - best.pa) / best.d;
        const double angle = std::atan2(norm(cross(want, deepest.g.normal)), dot(want, deepest.g.normal));
        max_angle = std::max(max_angle, angle);
        CHECK(angle <= 1e-9);
      }
      if (n % 4 == 0) swaps += check_swap(a, pa, ra, b, pb, rb, r);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  MESSAGE(pairs << " pairs, " << touching << " touching (" << unique << " with unique closest points), " << total_points
                << " points (at most " << max_points << " a pair, " << dropped << " dropped), " << swaps
                << " points swap-checked; max |distance - reference| / size " << max_dist_err
                << ", max |emitted min - reference| / size " << max_min_err << ", max normal angle " << max_angle
                << " rad; " << seconds << " s in all, " << contact_seconds << " s in polyhedron_contacts");
  CHECK(touching > pairs / 4);
  CHECK(unique > touching * 9 / 10);
}
}  // namespace

TEST_CASE("polyhedron contact: random pairs against the brute-force core distance") {
  // Reference: min over vertex-triangle (Ericson 5.1.5) and segment-segment (Ericson 5.1.9, clamped) distances,
  // no Voronoi test. Tolerances: distance 1e-12 of the body size (round-off of a few operations on O(1) m
  // coordinates is ~1e-15 m); normal 1e-9 rad where the closest points are unique (all reference pairs within
  // 1e-9 m of the minimum share them within 1e-7 m); touching decision exact outside a 1e-12 band.
  random_pairs_check(10000, false, 20240613);
}

TEST_CASE("polyhedron contact: points, segments and polygons (spheres, capsules, plates) against polyhedra") {
  // The same reference and tolerances, a being a degenerate core.
  random_pairs_check(2000, true, 20240614);
}

TEST_CASE("polyhedron contact: canonical stacks, points, normals and a weight carried") {
  // References: the geometry of each stack by hand; the linear law's normal force kn * overlap, so equal overlaps
  // share the weight W equally. Tolerances 1e-12 (a few roundings of O(1) numbers).
  const double ra = 0.05, rb = 0.05, gap = 0.08, overlap = ra + rb - gap, W = 1000.0;
  const Body big(box(1, 1, 1)), cube(box(0.5, 0.5, 0.5));
  auto kinds_are = [](const Result& r, FeaturePair k) {
    return std::all_of(r.hits.begin(), r.hits.end(), [&](const Hit& h) { return sh::polyhedron_key_kind(h.key) == k; });
  };
  SUBCASE("a cube on a larger cube, face on face: its 4 corners") {
    const Pose pb{}, pa{{0.1, -0.2, 1.5 + gap}, about({0, 0, 1}, 0.3)};
    const Result r = contacts(cube, pa, ra, big, pb, rb);
    REQUIRE(r.hits.size() == 4);
    CHECK(kinds_are(r, FeaturePair::vertex_face));
    for (const Hit& h : r.hits) {
      CHECK(norm(h.g.normal - V3{0, 0, -1}) < 1e-12);
      CHECK(std::abs(h.g.overlap - overlap) < 1e-12);
      CHECK(std::abs(h.point.z - (1.0 + rb - overlap / 2)) < 1e-12);
    }
    const V3 f = spring_force_on_a(r, W / (4 * overlap));
    CHECK(norm(f - V3{0, 0, W}) < 1e-9 * W);
    CHECK(check_swap(cube, pa, ra, big, pb, rb, r) == 4);
  }
  SUBCASE("two equal cubes turned 45 degrees, face on face: 8 edge crossings") {
    const Pose pb{}, pa{{0, 0, 1.0 + gap}, about({0, 0, 1}, icedem::math::pi<double> / 4)};
    const Result r = contacts(cube, pa, ra, cube, pb, rb);
    REQUIRE(r.hits.size() == 8);
    CHECK(kinds_are(r, FeaturePair::edge_edge));
    for (const Hit& h : r.hits) {
      CHECK(norm(h.g.normal - V3{0, 0, -1}) < 1e-12);
      CHECK(std::abs(h.g.overlap - overlap) < 1e-12);
      // The octagon's corners: on both squares' boundaries, |x| + |y| = 1/sqrt(2) or max(|x|, |y|) = 1/2.
      CHECK(std::abs(std::max(std::abs(h.point.x), std::abs(h.point.y)) - 0.5) < 1e-12);
      CHECK(std::abs(std::abs(h.point.x) + std::abs(h.point.y) - std::sqrt(0.5)) < 1e-12);
    }
    const V3 f = spring_force_on_a(r, W / (8 * overlap));
    CHECK(norm(f - V3{0, 0, W}) < 1e-9 * W);
    CHECK(check_swap(cube, pa, ra, cube, pb, rb, r) == 8);
  }
  SUBCASE("two boxes edge across edge: 1") {
    const Body along_x(box(1, 0.2, 0.2)), along_y(box(0.2, 1, 0.2));
    const double h = 0.2 * std::sqrt(2.0);
    const Pose pb{{}, about({0, 1, 0}, icedem::math::pi<double> / 4)};
    const Pose pa{{0, 0, 2 * h + gap}, about({1, 0, 0}, icedem::math::pi<double> / 4)};
    const Result r = contacts(along_x, pa, ra, along_y, pb, rb);
    REQUIRE(r.hits.size() == 1);
    CHECK(kinds_are(r, FeaturePair::edge_edge));
    CHECK(norm(r.hits[0].g.normal - V3{0, 0, -1}) < 1e-12);
    CHECK(norm(r.hits[0].point - V3{0, 0, h + rb - overlap / 2}) < 1e-12);
    CHECK(check_swap(along_x, pa, ra, along_y, pb, rb, r) == 1);
  }
  SUBCASE("a corner on a face: 1") {
    const double h = 0.5 * std::sqrt(3.0);
    const Pose pb{}, pa{{0.2, 0.1, 1.0 + h + gap}, corner_down()};
    const Result r = contacts(cube, pa, ra, big, pb, rb);
    REQUIRE(r.hits.size() == 1);
    CHECK(kinds_are(r, FeaturePair::vertex_face));
    CHECK(norm(r.hits[0].g.normal - V3{0, 0, -1}) < 1e-12);
    CHECK(norm(r.hits[0].point - V3{0.2, 0.1, 1.0 + rb - overlap / 2}) < 1e-12);
    CHECK(check_swap(cube, pa, ra, big, pb, rb, r) == 1);
  }
  SUBCASE("a corner on an edge: 1") {
    const Body ridge(box(1, 0.5, 0.5));
    const double h = 0.5 * std::sqrt(3.0), top = 0.5 * std::sqrt(2.0);
    const Pose pb{{}, about({1, 0, 0}, icedem::math::pi<double> / 4)}, pa{{0.3, 0, top + h + gap}, corner_down()};
    const Result r = contacts(cube, pa, ra, ridge, pb, rb);
    REQUIRE(r.hits.size() == 1);
    CHECK(kinds_are(r, FeaturePair::vertex_edge));
    CHECK(norm(r.hits[0].g.normal - V3{0, 0, -1}) < 1e-12);
    CHECK(norm(r.hits[0].point - V3{0.3, 0, top + rb - overlap / 2}) < 1e-12);
    CHECK(check_swap(cube, pa, ra, ridge, pb, rb, r) == 1);
  }
}

TEST_CASE("polyhedron contact: a corner sliding over a face keeps its key, then meets the edge") {
  // A corner-down cube slides along x over the larger cube's top face (edge at x = 1): while the corner is over
  // the face its one point keeps the key (vertex_face, corner, top face); past the edge it is (vertex_edge,
  // corner, top edge) with the same corner, and the distance follows sqrt(gap^2 + (x - 1)^2) (tolerance 1e-12).
  const double ra = 0.05, rb = 0.05, gap = 0.08, h = 0.5 * std::sqrt(3.0);
  const Body big(box(1, 1, 1)), cube(box(0.5, 0.5, 0.5));
  unsigned face_key = 0, edge_key = 0;
  int over_face = 0, over_edge = 0;
  for (int k = 0; k <= 64; ++k) {
    const double x = -0.5 + k * 0.025 + 0.0003;  // the corner from x = -0.4997 over the edge (x = 1) to 1.1003
    const Pose pb{}, pa{{x, 0.3, 1.0 + h + gap}, corner_down()};
    const Result r = contacts(cube, pa, ra, big, pb, rb);
    const double want = x < 1.0 ? gap : std::hypot(gap, x - 1.0);
    if (want >= ra + rb) {
      CHECK(r.hits.empty());
      continue;
    }
    REQUIRE(r.hits.size() == 1);
    CHECK(std::abs(ra + rb - r.hits[0].g.overlap - want) < 1e-12);
    const unsigned key = r.hits[0].key;
    if (x < 1.0) {
      if (over_face++ == 0) face_key = key;
      CHECK(key == face_key);
      CHECK(sh::polyhedron_key_kind(key) == FeaturePair::vertex_face);
    } else {
      if (over_edge++ == 0) edge_key = key;
      CHECK(key == edge_key);
      CHECK(sh::polyhedron_key_kind(key) == FeaturePair::vertex_edge);
      CHECK(sh::polyhedron_key_id_a(key) == sh::polyhedron_key_id_a(face_key));
    }
  }
  CHECK(over_face == 60);
  CHECK(over_edge >= 1);
}

TEST_CASE("polyhedron contact: intersecting cores are reported and emit nothing") {
  const Body cube(box(0.5, 0.5, 0.5)), big(box(1, 1, 1)),
      tet(geo::convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
  const double r = 0.05;
  struct Case {
    const Body* a;
    Pose pa;
    const Body* b;
    bool intersecting;
  };
  const Case cases[] = {
      {&cube, {{0.1, -0.2, 1.5 - 0.1}, about({0, 0, 1}, 0.3)}, &big, true},  // sunk 0.1 m into the face
      {&cube, {{0.1, -0.2, 1.5 - 1e-6}, {}}, &big, true},                    // sunk 1 um
      {&cube, {{0.1, -0.2, 1.5 + 1e-6}, {}}, &big, false},                   // 1 um apart
      {&cube, {{0.2, 0.1, 0.0}, about({1, 2, 3}, 0.7)}, &big, true},         // inside
      {&big, {{0.2, 0.1, 0.0}, about({1, 2, 3}, 0.7)}, &cube, true},         // around
      {&tet, {{0.3, 0.3, 0.3}, about({1, -1, 0}, 2.0)}, &cube, true},        // crossing
      {&cube, {{1.0, 0.0, 0.0}, about({0, 1, 0}, 0.5)}, &cube, true},        // edge through a face
  };
  int n = 0;
  for (const Case& c : cases) {
    CAPTURE(n++);
    const Result res = contacts(*c.a, c.pa, r, *c.b, Pose{}, r);
    CHECK(res.status.intersecting == c.intersecting);
    if (c.intersecting) {
      CHECK(res.hits.empty());
      CHECK(res.status.emitted == 0);
    } else {
      CHECK(res.hits.size() == 4);
      CHECK(std::abs(res.status.distance - 1e-6) < 1e-12);
    }
  }
}

namespace {
/// The keys polyhedron_contacts<K> should keep from the full list: the K deepest, ties to the smaller key, in key
/// order.
std::vector<unsigned> deepest_keys(std::vector<Hit> all, int k) {
  std::sort(all.begin(), all.end(), [](const Hit& x, const Hit& y) {
    return x.g.overlap != y.g.overlap ? x.g.overlap > y.g.overlap : x.key < y.key;
  });
  std::vector<unsigned> keys;
  for (int i = 0; i < k && i < static_cast<int>(all.size()); ++i) keys.push_back(all[i].key);
  std::sort(keys.begin(), keys.end());
  return keys;
}
template <int K>
void check_cap(const Body& a, const Pose& pa, const Body& b, const Pose& pb, double r, int n_all) {
  const Result full = contacts<32>(a, pa, r, b, pb, r);
  REQUIRE(static_cast<int>(full.hits.size()) == n_all);
  const Result capped = contacts<K>(a, pa, r, b, pb, r);
  CHECK(capped.status.emitted == std::min(K, n_all));
  CHECK(capped.status.dropped == std::max(0, n_all - K));
  std::vector<unsigned> got;
  for (const Hit& h : capped.hits) got.push_back(h.key);
  CHECK(got == deepest_keys(full.hits, K));
}
}  // namespace

TEST_CASE("polyhedron contact: two hexagonal prisms meet in 12 points; the cap keeps the deepest") {
  // Two hexagons turned 30 degrees overlap in a dodecagon: 12 edge crossings (the K >= 12).
  const double r = 0.04, gap = 0.06;
  const Body lower(hex_prism(1.0, 0.5, 0.0)), upper(hex_prism(1.0, 0.5, icedem::math::pi<double> / 6));
  const Pose pb{}, pa{{0, 0, 0.5 + gap}, {}};
  const Result r16 = contacts<16>(upper, pa, r, lower, pb, r);
  CHECK(r16.status.emitted == 12);
  CHECK(r16.status.dropped == 0);
  CHECK(std::all_of(r16.hits.begin(), r16.hits.end(),
                    [](const Hit& h) { return sh::polyhedron_key_kind(h.key) == FeaturePair::edge_edge; }));
  check_cap<12>(upper, pa, lower, pb, r, 12);
  check_cap<8>(upper, pa, lower, pb, r, 12);
  // A tilted cube on a larger one: 4 corners at 2 depths; K = 2 keeps the lower pair, K = 3 adds the smaller key.
  const Body cube(box(0.5, 0.5, 0.5)), big(box(1, 1, 1));
  const Pose tilted{{0.1, 0.0, 1.5 + 0.05}, about({1, 0, 0}, 0.02)};
  check_cap<2>(cube, tilted, big, Pose{}, 0.05, 4);
  check_cap<3>(cube, tilted, big, Pose{}, 0.05, 4);
  const Result r2 = contacts<2>(cube, tilted, 0.05, big, Pose{}, 0.05);
  REQUIRE(r2.hits.size() == 2);
  CHECK(r2.hits[0].g.overlap == doctest::Approx(r2.hits[1].g.overlap).epsilon(1e-12));
  CHECK(check_swap(upper, pa, r, lower, pb, r, r16) == 12);
}

TEST_CASE("polyhedron: early rejection never rejects a touching pair") {
  // polyhedra_apart (the rejection in front of the full scan, DilatedPolyhedron::pair_contacts) against the full
  // scan and the brute-force reference: a pair it rejects must be one the scan finds apart with nothing emitted or
  // dropped (the status the engine then stores), and one the reference finds no nearer than ra + rb. Pairs: the
  // random cores of the tests above (a degenerate 1 in 4), at a random distance up to 3 (ra + rb), far (up to the
  // bounding spheres' sum), just outside and just inside contact (ra + rb times 1 +- 1e-3 ... 1e-12, placed by the
  // same 1-Lipschitz iteration, run until the reference distance is within 1e-14 m of its target), and
  // intersecting (one centre near the other's, mostly).
  std::mt19937_64 rng(20250601);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int pairs = 20000;
  int rejected = 0, touching = 0, intersecting = 0, beyond = 0, beyond_rejected = 0, near_out = 0,
      near_out_rejected = 0, near_in = 0, near_in_touching = 0, unplaced = 0;
  double max_placement_err = 0.0, closest_rejected = 1e300;
  for (int n = 0; n < pairs; ++n) {
    const Body a(n % 4 == 3 ? random_degenerate_core(rng) : random_core(rng)), b(random_core(rng));
    const double ra = 0.01 + 0.2 * u(rng), rb = 0.01 + 0.2 * u(rng), reach = ra + rb;
    const Pose pa{{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}, random_rotation(rng)};
    Pose pb{{}, random_rotation(rng)};
    const V3 dir = random_unit(rng);
    const int kind = n % 5;
    const double tiny = std::pow(10.0, -3.0 - 3.0 * static_cast<int>(u(rng) * 4));  // 1e-3, 1e-6, 1e-9, 1e-12
    double target = 0.0;
    bool placed = false;
    if (kind == 0) target = (0.1 + 2.9 * u(rng)) * reach;
    if (kind == 1) target = reach + u(rng) * (a.size + b.size);
    if (kind == 2) target = reach * (1 + tiny);
    if (kind == 3) target = reach * (1 - tiny);
    if (kind == 4) {
      pb.x = pa.x + (0.05 * std::min(a.size, b.size)) * dir;
    } else {
      // A line along which the cores never come within the target (neither holds its origin) leaves the pair
      // unplaced: it still counts for the rejection, not as a near one.
      double s = a.size + b.size + target;
      for (int it = 0; it < 200; ++it) {
        pb.x = pa.x + s * dir;
        const double d = reference_distance(a, pa, b, pb);
        if (std::abs(d - target) <= 1e-14) placed = true;
        if (placed || (kind < 2 && it >= 5) || s < -(a.size + b.size)) break;
        s -= d - target;
      }
    }
    const bool apart = sh::polyhedra_apart(a.view(), pa, ra, a.size + ra, b.view(), pb, rb, b.size + rb);
    const Result full = contacts(a, pa, ra, b, pb, rb);
    // The reference is the cores' distance only where they are disjoint (one centre near the other's may or may
    // not put them into each other).
    const double d_ref = full.status.intersecting ? 0.0 : reference_distance(a, pa, b, pb);
    if (apart) {
      ++rejected;
      CHECK(full.status.emitted == 0);
      CHECK(full.status.dropped == 0);
      CHECK_FALSE(full.status.intersecting);
      CHECK(full.status.max_overlap == 0.0);
      CHECK(d_ref >= reach);
      closest_rejected = std::min(closest_rejected, d_ref - reach);
    }
    if (full.status.emitted > 0) ++touching;
    if (full.status.intersecting) ++intersecting;
    if (d_ref > 1.5 * reach) {
      ++beyond;
      if (apart) ++beyond_rejected;
    }
    if (kind == 2 || kind == 3) {
      if (placed) max_placement_err = std::max(max_placement_err, std::abs(d_ref - target));
      unplaced += placed ? 0 : 1;
    }
    if (kind == 3 && placed) {
      ++near_in;
      if (full.status.emitted > 0) ++near_in_touching;
    }
    if (kind == 2 && placed && tiny >= 1e-6) {
      ++near_out;
      if (apart) ++near_out_rejected;
    }
  }
  MESSAGE(pairs << " pairs: " << rejected << " rejected, " << touching << " touching and " << intersecting
                << " intersecting in the full scan; " << beyond_rejected << " of " << beyond
                << " beyond 1.5 (ra + rb) rejected, " << near_out_rejected << " of " << near_out
                << " within 1e-3 of ra + rb outside; " << near_in_touching << " of " << near_in
                << " just inside touching; placed within " << max_placement_err << " m of the targets, " << unplaced
                << " near ones unplaced; the nearest rejected " << closest_rejected << " m beyond ra + rb");
  CHECK(max_placement_err <= 1e-14);
  CHECK(near_in_touching == near_in);
  CHECK(unplaced < pairs / 20);
  CHECK(touching > pairs / 4);
  CHECK(intersecting > pairs / 10);
  // The rejection is worth its cost: it proves most pairs well apart apart.
  CHECK(beyond_rejected > beyond / 2);
}

TEST_CASE("polyhedron: early rejection finds level prism floes side by side apart to within its margin") {
  // Two level hexagonal prisms (flat floes), side faces parallel at a gap g: the side face's normal is a separating
  // axis with gap g exactly, so polyhedra_apart proves them apart at g = ra + rb + 1 um, above its margin (1e-9 of
  // the coordinates' scale: 3e-10 m at the origin, 2.8e-7 m 100 m out), and not at g = ra + rb - 1e-11 m, where the
  // full scan emits their points.
  const double r = 0.005;
  const Body floe(hex_prism(0.1, 0.05, 0.0));
  const double apothem = 0.1 * std::cos(icedem::math::pi<double> / 6);
  // The hexagon's corners are at 0, 60, ... degrees: its side faces face 30, 90, ... degrees.
  const V3 normal{std::cos(icedem::math::pi<double> / 6), std::sin(icedem::math::pi<double> / 6), 0.0};
  // Both turned about z by the same angle: still parallel faces.
  const Q q = about({0, 0, 1}, 0.3);
  for (const V3 x0 : {V3{0.03, 0.02, 0.0}, V3{100.0, -40.0, 0.0}}) {
    for (const double excess : {1e-6, -1e-11}) {
      const Pose pa{x0, q}, pb{x0 + icedem::math::rotate(q, (2 * apothem + 2 * r + excess) * normal), q};
      const bool apart = sh::polyhedra_apart(floe.view(), pa, r, floe.size + r, floe.view(), pb, r, floe.size + r);
      const Result full = contacts(floe, pa, r, floe, pb, r);
      CAPTURE(x0.x);
      CAPTURE(excess);
      CHECK(apart == (excess > 0));
      CHECK((full.status.emitted > 0) == (excess < 0));
      CHECK_FALSE(full.status.intersecting);
    }
  }
}

TEST_CASE("polyhedron: the wall's early rejection never rejects a touching triangle") {
  // polyhedron_triangle_apart (in front of polyhedron_triangle_contacts, DilatedPolyhedron::wall_contacts) on random
  // cores against triangles: a triangle it rejects must be one the full scan finds apart, nothing emitted or
  // dropped. Three kinds, 4000 of each: random triangles (vertices within 2 m of the core); a large triangle
  // (inradius 5 m) in a plane at a set distance from the core's lowest vertex along a random normal, so the core's
  // distance from it is that distance exactly: r (1 - tiny), which the scan must find touching and the rejection
  // keep, and r (1 + tiny), tiny >= 1e-5 (above the margin, 1e-9 of a coordinate scale of about 15 m), which the
  // plane proves apart; and triangles beside the core (the large one's plane turned to cut through the core, moved
  // off along a core face's normal).
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int rejected = 0, random_rejected = 0, near_in = 0, near_in_kept = 0, near_in_touching = 0, near_out = 0,
      near_out_rejected = 0, beside = 0, beside_rejected = 0;
  auto lone = sh::LoneTriangle{};
  for (int n = 0; n < 12000; ++n) {
    const Body a(random_core(rng));
    const double r = 0.01 + 0.2 * u(rng);
    const Pose pa{{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}, random_rotation(rng)};
    const int kind = n % 3;
    V3 t[3];
    bool inside = false, outside = false;
    if (kind == 0) {
      for (auto& v : t) v = pa.x + 2.0 * V3{2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1};
    } else {
      // The plane: normal nn, through a point at distance `target` below the core's lowest vertex along nn.
      V3 nn = random_unit(rng);
      double low = 1e300;
      for (Index k = 0; k < a.view().n_vertices; ++k)
        low = std::min(low, dot(nn, pa.x + icedem::math::rotate(pa.q, a.view().vertices[k])));
      const double tiny = std::pow(10.0, -5.0 - 2.0 * static_cast<int>(u(rng) * 3));  // 1e-5, 1e-7, 1e-9
      double target = 0;
      if (kind == 1) {
        inside = n % 2 == 0;
        outside = !inside;
        target = r * (inside ? 1 - tiny : 1 + tiny);
        if (outside && tiny < 1e-5 * 0.99) outside = false;  // below the margin: the rejection may keep it
      } else {
        // A face of the core as the axis: the triangle's plane contains that face's normal, and the triangle lies
        // wholly in front of the face, 0.5 r ... 3 r beyond its dilation.
        const Index f = static_cast<Index>(u(rng) * a.view().n_faces) % a.view().n_faces;
        const V3 fn = icedem::math::rotate(pa.q, a.view().face_normals[f]);
        double top = -1e300;
        for (Index k = 0; k < a.view().n_vertices; ++k)
          top = std::max(top, dot(fn, pa.x + icedem::math::rotate(pa.q, a.view().vertices[k])));
        // In a plane holding fn: two vertices on a line 1.5 r ... 4 r in front of the face, the third beyond.
        const V3 e = normalized_or_zero(cross(fn, random_unit(rng)));
        const V3 base = pa.x + fn * (top - dot(fn, pa.x) + (1.5 + 2.5 * u(rng)) * r);
        t[0] = base - 10.0 * e;
        t[1] = base + 10.0 * e;
        t[2] = base + 10.0 * fn;
        ++beside;
      }
      if (kind == 1) {
        const V3 e1 = normalized_or_zero(cross(nn, std::abs(nn.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0}));
        const V3 e2 = cross(nn, e1);
        const V3 c = nn * (low - target) + (pa.x - nn * dot(nn, pa.x));
        // An equilateral triangle about c, inradius 5 m (circumradius 10 m).
        for (int k = 0; k < 3; ++k) {
          const double ang = 2 * icedem::math::pi<double> * k / 3;
          t[k] = c + 10.0 * (std::cos(ang) * e1 + std::sin(ang) * e2);
        }
      }
    }
    const bool apart = sh::polyhedron_triangle_apart(a.view(), pa, r, a.size + r, t[0], t[1], t[2]);
    int emitted = 0;
    const auto full = sh::polyhedron_triangle_contacts<12>(
        a.view(), pa, r, 1.0, t[0], t[1], t[2], lone,
        [&](unsigned, const icedem::contact::ContactGeometry<double>&, const V3&) { ++emitted; });
    CHECK(emitted == full.emitted);
    if (apart) {
      ++rejected;
      if (kind == 0) ++random_rejected;
      CHECK(full.emitted == 0);
      CHECK(full.dropped == 0);
      CHECK_FALSE(full.intersecting);
      CHECK(full.max_overlap == 0.0);
    }
    if (inside) {
      ++near_in;
      if (!apart) ++near_in_kept;
      if (full.emitted > 0) ++near_in_touching;
    }
    if (outside) {
      ++near_out;
      if (apart) ++near_out_rejected;
    }
    if (kind == 2 && apart) ++beside_rejected;
  }
  MESSAGE(rejected << " of 12000 rejected (" << random_rejected << " of 4000 random); " << near_in_kept << " of "
                   << near_in << " just inside kept, " << near_in_touching << " touching; " << near_out_rejected
                   << " of " << near_out << " just outside rejected; " << beside_rejected << " of " << beside
                   << " beside a face rejected");
  CHECK(near_in_kept == near_in);
  CHECK(near_in_touching == near_in);
  CHECK(near_out_rejected == near_out);
  CHECK(beside_rejected == beside);
  CHECK(random_rejected > 0);
}
