// SPDX-License-Identifier: MIT
// Narrow phase of two dilated convex polyhedra: feature pairs in their Voronoi regions, one contact point each.
#pragma once

#include <cmath>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/macros.hpp"
#include "icedem/core/types.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::shapes {

/// A convex core in its body frame, as flat arrays a kernel can read (pointers and counts, no ownership). The
/// host packs a geometry::ConvexCore into it (geometry/core_table.hpp): the same vertices, faces and edges, so
/// a solid (dimension 3), a flat polygon (two faces, front and back), a segment (one edge whose faces are
/// no_index) or a point (one vertex) are all cores. Faces are planar convex loops, counter-clockwise seen from
/// outside; edge e runs edge_a[e] -> edge_b[e] in the loop of face edge_left[e] and back in edge_right[e].
/// Every count is below polyhedron_max_features (the key layout).
template <class T>
struct CoreView {
  const math::Vec3<T>* vertices = nullptr;      ///< Vertex positions, m.
  Index n_vertices = 0;                         ///< Number of vertices.
  const math::Vec3<T>* face_normals = nullptr;  ///< Outward unit normal of each face (dimensionless).
  const T* face_offsets = nullptr;              ///< Plane offset d of each face (n . x = d on the face), m.
  Index n_faces = 0;                            ///< Number of faces.
  const Index* face_begin = nullptr;     ///< n_faces + 1 offsets: face f's loop is face_vertices[begin[f], begin[f+1]).
  const Index* face_vertices = nullptr;  ///< The faces' vertex loops, one after the other.
  const Index* edge_a = nullptr;         ///< First vertex of each edge.
  const Index* edge_b = nullptr;         ///< Second vertex of each edge.
  const Index* edge_left = nullptr;      ///< Face whose loop runs a -> b; no_index for a segment.
  const Index* edge_right = nullptr;     ///< Face whose loop runs b -> a; no_index for a segment.
  Index n_edges = 0;                     ///< Number of edges.
};

/// Placement of a body: x_world = x + rotate(q, x_body). World-frame arrays pass with the identity pose, which
/// leaves them bit for bit unchanged (rotation by the identity quaternion and translation by 0 are exact).
template <class T>
struct Pose {
  math::Vec3<T> x{};  ///< Position of the body frame's origin, m.
  math::Quat<T> q{};  ///< Body -> world rotation, unit quaternion.
};

/// The kinds of feature pair, a's feature first; their order is the order of emission.
enum class FeaturePair : unsigned {
  vertex_face = 0,   ///< a vertex of a in the Voronoi region of a face of b
  face_vertex = 1,   ///< a vertex of b in the Voronoi region of a face of a
  edge_edge = 2,     ///< an edge of a and an edge of b, each in the other's Voronoi region
  vertex_edge = 3,   ///< a vertex of a in the Voronoi region of an edge of b
  edge_vertex = 4,   ///< a vertex of b in the Voronoi region of an edge of a
  vertex_vertex = 5  ///< a vertex of a and a vertex of b, each in the other's Voronoi region
};

/// Bits of one feature id in a contact key.
inline constexpr unsigned polyhedron_key_id_bits = 14;
/// Exclusive limit on the vertices, edges and faces of one core (each counted separately): 2^14 = 16384.
inline constexpr Index polyhedron_max_features = Index{1} << polyhedron_key_id_bits;

/// The key of a contact point, stable while the same feature pair stays in contact (so its history survives a
/// vertex sliding over a face): bits 30-28 the FeaturePair, bits 27-14 a's feature id, bits 13-0 b's feature
/// id; bit 31 is 0, so key + 1 never wraps (neighbor::KeyedHistory stores key + 1). Keys ascend in emission order.
ICEDEM_HD ICEDEM_INLINE constexpr unsigned polyhedron_key(FeaturePair kind, Index id_a, Index id_b) {
  return (static_cast<unsigned>(kind) << (2 * polyhedron_key_id_bits)) | (id_a << polyhedron_key_id_bits) | id_b;
}
/// The FeaturePair of a key.
ICEDEM_HD ICEDEM_INLINE constexpr FeaturePair polyhedron_key_kind(unsigned key) {
  return static_cast<FeaturePair>(key >> (2 * polyhedron_key_id_bits));
}
/// a's feature id of a key.
ICEDEM_HD ICEDEM_INLINE constexpr Index polyhedron_key_id_a(unsigned key) {
  return (key >> polyhedron_key_id_bits) & (polyhedron_max_features - 1);
}
/// b's feature id of a key.
ICEDEM_HD ICEDEM_INLINE constexpr Index polyhedron_key_id_b(unsigned key) {
  return key & (polyhedron_max_features - 1);
}
/// The key the same feature pair has with a and b swapped.
ICEDEM_HD ICEDEM_INLINE constexpr unsigned polyhedron_swapped_key(unsigned key) {
  const unsigned k = static_cast<unsigned>(polyhedron_key_kind(key));
  const unsigned swapped = k == 0u ? 1u : k == 1u ? 0u : k == 3u ? 4u : k == 4u ? 3u : k;
  return polyhedron_key(static_cast<FeaturePair>(swapped), polyhedron_key_id_b(key), polyhedron_key_id_a(key));
}

/// What polyhedron_contacts found.
template <class T>
struct PolyhedronContactStatus {
  int emitted = 0;            ///< Contact points emitted (at most K).
  int dropped = 0;            ///< Touching feature pairs beyond K, the shallowest, not emitted.
  bool intersecting = false;  ///< The cores intersect (or touch within round-off): nothing is emitted.
  T distance = T(0);          ///< Distance between the cores, m (0 when intersecting).
  T max_overlap = T(0);       ///< Overlap ra + rb - d of the deepest emitted point, m (0 when none).
};

/// Relative tolerance of the Voronoi-region tests (a cosine, or a length over the feature's size): features on
/// a region's boundary (a cube's corner exactly on a face, edges crossing exactly in parallel planes) pass on
/// both sides, so a boundary never loses a contact; within this band a point may be found twice.
template <class T>
inline constexpr T polyhedron_region_tol = T(1e-9);

namespace detail {

/// One candidate contact: its key, distance between the closest points (m), unit normal from a's closest point
/// to b's, and the closest points on a and b (m).
template <class T>
struct PolyCandidate {
  unsigned key;
  T distance;
  math::Vec3<T> normal;
  math::Vec3<T> on_a;
  math::Vec3<T> on_b;
};

/// A point kept for emission: key, overlap (m), normal, contact point (m).
template <class T>
struct PolyPoint {
  unsigned key;
  T overlap;
  math::Vec3<T> normal;
  math::Vec3<T> point;
};

/// A core and its pose.
template <class T>
struct PosedCore {
  const CoreView<T>& core;
  const Pose<T>& pose;
  /// World position of vertex i, m.
  ICEDEM_HD math::Vec3<T> vertex(Index i) const { return pose.x + math::rotate(pose.q, core.vertices[i]); }
  /// A world point in body coordinates, m.
  ICEDEM_HD math::Vec3<T> to_body(const math::Vec3<T>& w) const { return math::rotate_inverse(pose.q, w - pose.x); }
};

/// Whether the unit world direction u, leaving edge e of c, lies in the edge's normal cone: not into either face
/// (u . (n_left x d) <= 0 and u . (d x n_right) <= 0, d = b - a, each face's inward direction from the edge).
/// A segment's edge (no faces) takes every direction; the caller has u perpendicular to the edge.
template <class T>
ICEDEM_HD bool in_edge_cone(const PosedCore<T>& c, Index e, const math::Vec3<T>& u) {
  const Index fl = c.core.edge_left[e], fr = c.core.edge_right[e];
  if (fl == no_index) return true;
  const math::Vec3<T> ub = math::rotate_inverse(c.pose.q, u);
  const math::Vec3<T> d = c.core.vertices[c.core.edge_b[e]] - c.core.vertices[c.core.edge_a[e]];
  const T tol = polyhedron_region_tol<T> * math::norm(d);
  return math::dot(ub, math::cross(c.core.face_normals[fl], d)) <= tol &&
         math::dot(ub, math::cross(d, c.core.face_normals[fr])) <= tol;
}

/// Whether the unit world direction u, leaving vertex v of c, lies in the vertex's normal cone: u . (w - v) <= 0
/// for every neighbour w along an edge (for a convex core, the cone of directions in which v is extreme).
template <class T>
ICEDEM_HD bool in_vertex_cone(const PosedCore<T>& c, Index v, const math::Vec3<T>& u) {
  const math::Vec3<T> ub = math::rotate_inverse(c.pose.q, u);
  for (Index e = 0; e < c.core.n_edges; ++e) {
    const Index a = c.core.edge_a[e], b = c.core.edge_b[e];
    if (a != v && b != v) continue;
    const math::Vec3<T> d = c.core.vertices[a == v ? b : a] - c.core.vertices[v];
    if (math::dot(ub, d) > polyhedron_region_tol<T> * math::norm(d)) return false;
  }
  return true;
}

/// Vertex at world p (of the other core) against face f of c: true when p lies in front of the face plane and
/// projects into the face polygon (the face's Voronoi region, a prism), with the plane distance h (m), the foot
/// of p on the face (m) and the face's world normal.
template <class T>
ICEDEM_HD bool vertex_face(const math::Vec3<T>& p, const math::Vec3<T>& p_body, const PosedCore<T>& c, Index f, T& h,
                           math::Vec3<T>& foot, math::Vec3<T>& n_world) {
  const math::Vec3<T> n = c.core.face_normals[f];
  h = math::dot(n, p_body) - c.core.face_offsets[f];
  if (!(h > T(0))) return false;
  const Index b = c.core.face_begin[f], e = c.core.face_begin[f + 1];
  for (Index k = b; k < e; ++k) {
    const math::Vec3<T> w0 = c.core.vertices[c.core.face_vertices[k]];
    const math::Vec3<T> w1 = c.core.vertices[c.core.face_vertices[k + 1 < e ? k + 1 : b]];
    const math::Vec3<T> d = w1 - w0;
    // Inside the loop's edge w0 -> w1: on the side of n x d, within the tolerance times |d|.
    if (math::dot(p_body - w0, math::cross(n, d)) < -polyhedron_region_tol<T> * math::dot(d, d)) return false;
  }
  n_world = math::rotate(c.pose.q, n);
  foot = p - h * n_world;
  return true;
}

/// Vertex at world p (of the other core) against the line of edge e of c: true when p projects onto the segment,
/// with the distance (m) and the foot (m); the caller tests the edge's normal cone (in_edge_cone).
template <class T>
ICEDEM_HD bool vertex_on_edge(const math::Vec3<T>& p, const PosedCore<T>& c, Index e, T& dist, math::Vec3<T>& foot) {
  const math::Vec3<T> e0 = c.vertex(c.core.edge_a[e]), e1 = c.vertex(c.core.edge_b[e]);
  const math::Vec3<T> d = e1 - e0;
  const T t = math::dot(p - e0, d) / math::dot(d, d);
  if (!(t >= T(0) && t <= T(1))) return false;
  foot = e0 + t * d;
  dist = math::norm(p - foot);
  return dist > T(0);
}

/// Keeps the K deepest points of a stream that arrives in ascending key order, in that order; a point as deep as
/// a kept one loses to it (the smaller key wins), so the choice is deterministic.
template <class T, int K>
struct DeepestK {
  PolyPoint<T> kept[K];
  int count = 0;
  int dropped = 0;
  ICEDEM_HD void push(const PolyPoint<T>& p) {
    if (count < K) {
      kept[count++] = p;
      return;
    }
    ++dropped;
    int shallowest = 0;
    for (int i = 1; i < K; ++i) {
      // Ties go to the larger key (the later one): it is the one to drop.
      if (kept[i].overlap <= kept[shallowest].overlap) shallowest = i;
    }
    if (!(p.overlap > kept[shallowest].overlap)) return;
    for (int i = shallowest; i + 1 < K; ++i) kept[i] = kept[i + 1];
    kept[K - 1] = p;
  }
};

/// Whether the plane through a's closest point with normal n (from a toward b) has all of a's vertices on or
/// behind it and all of b's on or beyond the parallel plane through b's closest point, within the region
/// tolerance of each vertex's distance: the certificate that the candidate's distance is the cores' distance.
template <class T>
ICEDEM_HD bool separates(const PosedCore<T>& a, const PosedCore<T>& b, const PolyCandidate<T>& c) {
  for (Index i = 0; i < a.core.n_vertices; ++i) {
    const math::Vec3<T> d = a.vertex(i) - c.on_a;
    if (math::dot(c.normal, d) > polyhedron_region_tol<T> * (std::abs(d.x) + std::abs(d.y) + std::abs(d.z)))
      return false;
  }
  for (Index i = 0; i < b.core.n_vertices; ++i) {
    const math::Vec3<T> d = b.vertex(i) - c.on_b;
    if (math::dot(c.normal, d) < -polyhedron_region_tol<T> * (std::abs(d.x) + std::abs(d.y) + std::abs(d.z)))
      return false;
  }
  return true;
}

/// Whether the unit direction n is a separating axis of the cores: every vertex of b lies farther along n than
/// every vertex of a (the separating-axis theorem for convex polytopes: disjoint exactly when some axis separates
/// them). The fallback of `separates`, whose tolerance of 1e-9 of a vertex's distance is below the round-off of
/// bodies integrated side by side: two level prism floes 4.4 cm apart with coplanar faces and quaternions 1e-10
/// off level failed it by 1e-10 m over their 0.04 m height (the broken-ice CI case of tests/physics/
/// test_broken_ice.cpp, its first step) and were taken for intersecting, their contact lost.
template <class T>
ICEDEM_HD bool separating_axis(const PosedCore<T>& a, const PosedCore<T>& b, const math::Vec3<T>& n) {
  T hi_a = math::dot(n, a.vertex(0)), lo_b = math::dot(n, b.vertex(0));
  for (Index i = 1; i < a.core.n_vertices; ++i) {
    const T s = math::dot(n, a.vertex(i));
    if (s > hi_a) hi_a = s;
  }
  for (Index i = 1; i < b.core.n_vertices; ++i) {
    const T s = math::dot(n, b.vertex(i));
    if (s < lo_b) lo_b = s;
  }
  return lo_b > hi_a;
}

}  // namespace detail

/// Contact points of two dilated convex polyhedra: cores a and b (body frames placed by pa and pb) dilated by
/// radii ra and rb (m), effective mass m_eff (kg, passed through to the law). Calls
/// emit(key, contact::ContactGeometry<T>, point) once per touching feature pair, at most K times, in ascending
/// key order; returns the counts, whether the cores intersect, and the cores' distance.
///
/// Feature pairs, in this order (Voronoi regions of a convex polyhedron's features: Lin and Canny, "A fast
/// algorithm for incremental distance calculation", ICRA 1991; Mirtich, "V-Clip: fast and robust polyhedral
/// collision detection", ACM Trans. Graphics 17(3), 1998):
/// - each vertex of a in the Voronoi region of a face of b (in front of the plane, projecting into the polygon),
///   then each vertex of b against the faces of a: distance = plane distance;
/// - each edge of a with each edge of b whose lines' closest points lie on both segments and whose direction lies
///   in both edges' normal cones (closest points of lines: Ericson, "Real-Time Collision Detection", 2005, sec.
///   5.1.9; parallel edges are left to their vertex-edge pairs);
/// - each vertex of a in the Voronoi region of an edge of b, then each vertex of b against the edges of a;
/// - each vertex of a with each vertex of b, the direction in both vertices' normal cones.
/// A vertex tests only whether it lies in the other core's feature region, so a box resting face-down on a
/// larger one stands on its 4 corners however it tilts; an edge pair and a vertex pair test both sides. For
/// separated cores every closest feature pair is found once (on a region boundary, within polyhedron_region_tol,
/// possibly twice). A pair is a contact when its distance d satisfies 0 < d < ra + rb: normal = unit vector from
/// a's closest point p_a to b's p_b, overlap = ra + rb - d, point = (p_a + p_b)/2 + normal (ra - rb)/2 (the
/// middle of the overlap along the normal, = p_a + normal (ra - overlap/2)), radius R* = ra rb / (ra + rb).
/// The dilated-polyhedron (spheropolyhedron) contact by the cores' features follows Galindo-Torres and Pedroso,
/// "Molecular dynamics simulations of complex-shaped particles using Voronoi-based spheropolyhedra", Phys. Rev. E
/// 81, 061303 (2010), here with the Voronoi tests that keep each closest feature pair once.
///
/// Over K touching pairs, the K deepest are kept (ties to the smaller key), still in key order, and the rest
/// counted in dropped; max_overlap is the deepest kept one's overlap. Intersecting cores have no feature
/// distance: the smallest candidate is kept only if the plane through it separates the cores
/// (detail::separates), or, within the round-off that test does not allow for, its normal is a separating axis
/// (detail::separating_axis: distance then within that round-off of the cores'); otherwise nothing is emitted
/// and intersecting is set. Swapping a and b swaps the keys (polyhedron_swapped_key), negates every normal and
/// leaves the points and overlaps, bit for bit (the arithmetic of each pair is the same either way).
///
/// Cost O(Va Fb + Vb Fa + Ea Eb + Va Eb + Vb Ea + Va Vb) feature tests, each rotating its body-frame data by
/// the pose: pass world-frame views with identity poses to rotate the vertices once a step instead.
template <int K = 16, class T, class Emit>
ICEDEM_HD PolyhedronContactStatus<T> polyhedron_contacts(const CoreView<T>& a, const Pose<T>& pa, T ra,
                                                         const CoreView<T>& b, const Pose<T>& pb, T rb, T m_eff,
                                                         Emit&& emit) {
  static_assert(K >= 1, "at least one contact point per pair");
  using V = math::Vec3<T>;
  const detail::PosedCore<T> ca{a, pa}, cb{b, pb};
  const T reach = ra + rb;
  detail::DeepestK<T, K> keep;
  detail::PolyCandidate<T> best{0u, T(0), V{}, V{}, V{}};
  bool any = false;
  // A candidate at least as far as reach and as the nearest so far changes nothing: its region tests are skipped.
  auto matters = [&](T dist) { return dist < reach || !any || dist < best.distance; };
  auto take = [&](const detail::PolyCandidate<T>& c) {
    if (!any || c.distance < best.distance) best = c;
    any = true;
    if (c.distance < reach) {
      keep.push({c.key, reach - c.distance, c.normal, (c.on_a + c.on_b) / T(2) + c.normal * ((ra - rb) / T(2))});
    }
  };
  // Vertex of one core against the faces of the other; a's feature in the outer loop, so that keys ascend.
  for (int side = 0; side < 2; ++side) {
    const detail::PosedCore<T>& cv = side == 0 ? ca : cb;
    const detail::PosedCore<T>& cf = side == 0 ? cb : ca;
    for (Index outer = 0; outer < (side == 0 ? a.n_vertices : a.n_faces); ++outer) {
      for (Index inner = 0; inner < (side == 0 ? b.n_faces : b.n_vertices); ++inner) {
        const Index i = side == 0 ? outer : inner, f = side == 0 ? inner : outer;
        const V p = cv.vertex(i);
        T h;
        V foot, n;
        if (!detail::vertex_face(p, cf.to_body(p), cf, f, h, foot, n)) continue;
        if (side == 0) {
          take({polyhedron_key(FeaturePair::vertex_face, i, f), h, -n, p, foot});
        } else {
          take({polyhedron_key(FeaturePair::face_vertex, f, i), h, n, foot, p});
        }
      }
    }
  }
  // Edge against edge.
  for (Index ea = 0; ea < a.n_edges; ++ea) {
    const V p1 = ca.vertex(a.edge_a[ea]), d1 = ca.vertex(a.edge_b[ea]) - p1;
    const T aa = math::dot(d1, d1);
    for (Index eb = 0; eb < b.n_edges; ++eb) {
      const V p2 = cb.vertex(b.edge_a[eb]), d2 = cb.vertex(b.edge_b[eb]) - p2;
      const V r = p1 - p2;
      const T bb = math::dot(d1, d2), c = math::dot(d1, r), e = math::dot(d2, d2), f = math::dot(d2, r);
      const T denom = aa * e - bb * bb;
      // Parallel within 1e-10 rad: the vertex-edge pairs hold the contact.
      if (!(denom > T(1e-20) * (aa * e))) continue;
      const T s = (bb * f - c * e) / denom, t = (aa * f - bb * c) / denom;
      if (!(s >= T(0) && s <= T(1) && t >= T(0) && t <= T(1))) continue;
      const V on_a = p1 + s * d1, on_b = p2 + t * d2;
      const V w = on_b - on_a;
      const T dist = math::norm(w);
      if (!(dist > T(0)) || !matters(dist)) continue;
      const V n = w / dist;
      if (!detail::in_edge_cone(ca, ea, n) || !detail::in_edge_cone(cb, eb, -n)) continue;
      take({polyhedron_key(FeaturePair::edge_edge, ea, eb), dist, n, on_a, on_b});
    }
  }
  // Vertex of one core against the edges of the other, a's feature outside.
  for (int side = 0; side < 2; ++side) {
    const detail::PosedCore<T>& cv = side == 0 ? ca : cb;
    const detail::PosedCore<T>& ce = side == 0 ? cb : ca;
    for (Index outer = 0; outer < (side == 0 ? a.n_vertices : a.n_edges); ++outer) {
      for (Index inner = 0; inner < (side == 0 ? b.n_edges : b.n_vertices); ++inner) {
        const Index i = side == 0 ? outer : inner, e = side == 0 ? inner : outer;
        const V p = cv.vertex(i);
        T dist;
        V foot;
        if (!detail::vertex_on_edge(p, ce, e, dist, foot) || !matters(dist)) continue;
        if (!detail::in_edge_cone(ce, e, (p - foot) / dist)) continue;
        if (side == 0) {
          take({polyhedron_key(FeaturePair::vertex_edge, i, e), dist, (foot - p) / dist, p, foot});
        } else {
          take({polyhedron_key(FeaturePair::edge_vertex, e, i), dist, (p - foot) / dist, foot, p});
        }
      }
    }
  }
  // Vertex against vertex.
  for (Index i = 0; i < a.n_vertices; ++i) {
    const V p = ca.vertex(i);
    for (Index j = 0; j < b.n_vertices; ++j) {
      const V q = cb.vertex(j);
      const V w = q - p;
      const T dist = math::norm(w);
      if (!(dist > T(0)) || !matters(dist)) continue;
      const V n = w / dist;
      if (!detail::in_vertex_cone(ca, i, n) || !detail::in_vertex_cone(cb, j, -n)) continue;
      take({polyhedron_key(FeaturePair::vertex_vertex, i, j), dist, n, p, q});
    }
  }
  PolyhedronContactStatus<T> status;
  if (!any || !(detail::separates(ca, cb, best) || detail::separating_axis(ca, cb, best.normal))) {
    status.intersecting = true;
    return status;
  }
  status.distance = best.distance;
  status.emitted = keep.count;
  status.dropped = keep.dropped;
  if (keep.count > 0) {
    const T radius = ra * rb / reach;
    for (int k = 0; k < keep.count; ++k) {
      const detail::PolyPoint<T>& p = keep.kept[k];
      emit(p.key, contact::ContactGeometry<T>{p.normal, p.overlap, radius, m_eff}, p.point);
      if (p.overlap > status.max_overlap) status.max_overlap = p.overlap;
    }
  }
  return status;
}

/// Relative margin of polyhedra_apart, of the pair's coordinate scale S = |x_a|_1 + |x_b|_1 + reach_a + reach_b
/// (the positions and the bounding radii, m): a gap proves a pair apart only beyond ra + rb + 1e-9 S. It covers
/// the round-off of the gap itself and of the full scan's candidate distances (a few operations on coordinates of
/// size S, some 1e-15 S in double), and a vertex-face candidate's projection into its face within
/// polyhedron_region_tol (a foot up to 1e-9 L outside a face of size L puts the plane distance below the vertex's
/// distance D from the core by at most (1e-9 L)^2 / D, under 1e-9 S where ra + rb is above 1e-9 L).
template <class T>
inline constexpr T polyhedron_apart_tol = T(1e-9);

namespace detail {

/// Largest u . v over the vertices v of core c, for a direction u in c's body frame (m per unit of |u|).
template <class T>
ICEDEM_HD T core_support(const CoreView<T>& c, const math::Vec3<T>& u) {
  T hi = math::dot(u, c.vertices[0]);
  for (Index i = 1; i < c.n_vertices; ++i) {
    const T s = math::dot(u, c.vertices[i]);
    if (s > hi) hi = s;
  }
  return hi;
}

/// The gap between the cores along the world unit direction n (from a toward b): the lowest of b's vertices
/// along n minus the highest of a's, m. At most the cores' distance (each axis's projections of two convex sets
/// are at least as close as the sets), negative where the projections overlap.
template <class T>
ICEDEM_HD T axis_gap(const CoreView<T>& a, const Pose<T>& pa, const CoreView<T>& b, const Pose<T>& pb,
                     const math::Vec3<T>& n) {
  return math::dot(n, pb.x - pa.x) - core_support(a, math::rotate_inverse(pa.q, n)) -
         core_support(b, math::rotate_inverse(pb.q, -n));
}

/// Whether the outward normal of some face of c, as an axis, finds the other core o more than `need` away (m).
/// The face's plane offset is not taken for c's support: geometry::make_convex_core lets a vertex stand 1e-9 of
/// the core's size in front of a face's plane, so both supports are taken over the vertices.
template <class T>
ICEDEM_HD bool face_axis_apart(const CoreView<T>& c, const Pose<T>& pc, const CoreView<T>& o, const Pose<T>& po,
                               T need) {
  for (Index f = 0; f < c.n_faces; ++f) {
    if (axis_gap(c, pc, o, po, math::rotate(pc.q, c.face_normals[f])) > need) return true;
  }
  return false;
}

}  // namespace detail

/// Whether cores a and b (placed by pa and pb, dilated by ra and rb, m) surely do not touch: their distance is
/// above ra + rb by more than the round-off of either side (polyhedron_apart_tol), so that polyhedron_contacts
/// would emit nothing, drop nothing and find them apart, and may be skipped. Each of its candidates' distances is
/// that of a point on a's core from one on b's (a vertex, a foot on a face or an edge), so at least the cores'
/// distance D less round-off: none comes below ra + rb; and the closest feature pair of cores D apart passes its
/// region tests with a plane that separates them (detail::separates, or within round-off detail::separating_axis),
/// so they are not taken for intersecting. reach_a and reach_b (m) bound the dilated bodies
/// about their pose origins (DilatedPolyhedron's table reach: farthest core vertex + r). False says nothing; it
/// is a rejection in front of the full feature scan, three tests in the order of their cost, each a lower bound
/// on D (separating axes of convex sets: Gottschalk, Lin and Manocha, "OBBTree", SIGGRAPH 1996; Ericson,
/// "Real-Time Collision Detection", 2005, sec. 5.2.1):
/// - the bounding spheres: |x_b - x_a| - (reach_a - ra) - (reach_b - rb), O(1);
/// - the centre line's axis, O(Va + Vb);
/// - each face normal of a and of b as an axis, O((Fa + Fb)(Va + Vb)): for level prism floes, whose side faces
///   are vertical, these are their footprints' edge normals, along which two convex polygons' distance is
///   attained unless their closest points are two corners (then the centre line may still prove them apart).
///   In the ship in broken ice (its default field, 1.16 s) the three prove 28.6 %, 62.1 % and 7.7 % of the
///   candidate pairs apart, and leave 1.1 % apart unproven.
/// Against the full scan's O(Va Fb + Vb Fa + Ea Eb + Va Eb + Vb Ea + Va Vb) region tests, each rotating its
/// body-frame data by the pose.
template <class T>
ICEDEM_HD bool polyhedra_apart(const CoreView<T>& a, const Pose<T>& pa, T ra, T reach_a, const CoreView<T>& b,
                               const Pose<T>& pb, T rb, T reach_b) {
  const math::Vec3<T> dx = pb.x - pa.x;
  auto l1 = [](const math::Vec3<T>& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); };
  const T margin = polyhedron_apart_tol<T> * (l1(pa.x) + l1(pb.x) + reach_a + reach_b);
  const T far = reach_a + reach_b + margin;
  const T d2 = math::norm2(dx);
  if (d2 > far * far) return true;
  if (!(d2 > T(0))) return false;
  const T need = ra + rb + margin;
  if (detail::axis_gap(a, pa, b, pb, dx / std::sqrt(d2)) > need) return true;
  return detail::face_axis_apart(a, pa, b, pb, need) || detail::face_axis_apart(b, pb, a, pa, need);
}

}  // namespace icedem::shapes
