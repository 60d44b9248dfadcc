// SPDX-License-Identifier: MIT
// Broken ice as dilated polyhedra: a convex core Minkowski-summed with a sphere of radius r, the
// cores of all elements packed in one shape table.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/macros.hpp"
#include "icedem/core/types.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/shapes/concepts.hpp"
#include "icedem/shapes/polyhedron_contact.hpp"
#include "icedem/shapes/polyhedron_wall.hpp"
#include "icedem/shapes/triangle.hpp"

namespace icedem::shapes {

/// The cores of a DilatedPolyhedron table as a kernel reads them: each core's arrays in
/// CoreView's layout (vertex, face and edge indices local to the core), concatenated, with the
/// first entry of each core in the per-core offsets (n_cores + 1 each); per core its dilation
/// radius and what its elements' mass, bounding radius and water need; and each core's buoyant
/// hull (its faces moved out by r), packed the same way. Plain pointers and counts.
template <class T>
struct PolyhedronTableView {
  const math::Vec3<T>* vertices = nullptr;       ///< Body-frame vertices, m.
  const math::Vec3<T>* face_normals = nullptr;   ///< Outward unit normals (dimensionless).
  const T* face_offsets = nullptr;               ///< Plane offsets d (n . x = d), m.
  const Index* face_begin = nullptr;             ///< Per core n_faces + 1 offsets into its loops.
  const Index* face_vertices = nullptr;          ///< Face loops, counter-clockwise seen from outside.
  const Index* edge_a = nullptr;                 ///< First vertex of each edge.
  const Index* edge_b = nullptr;                 ///< Second vertex of each edge.
  const Index* edge_left = nullptr;              ///< Face whose loop runs a -> b.
  const Index* edge_right = nullptr;             ///< Face whose loop runs b -> a.
  const Index* vertex_first = nullptr;           ///< Per core: its first vertex.
  const Index* face_first = nullptr;             ///< Per core: its first face (face_begin from face_first + core).
  const Index* loop_first = nullptr;             ///< Per core: its first entry of face_vertices.
  const Index* edge_first = nullptr;             ///< Per core: its first edge.
  const T* radius = nullptr;                     ///< Per core: dilation radius r, m.
  const T* volume = nullptr;                     ///< Per core: volume of the dilated body, m^3.
  const math::Vec3<T>* unit_moments = nullptr;   ///< Per core: principal moments per unit density, m^5.
  const T* reach = nullptr;                      ///< Per core: bounding radius about the centroid, m.
  const math::Vec3<T>* hull_vertices = nullptr;  ///< Buoyant hull vertices, body frame, m.
  const math::Vec3<T>* hull_normals = nullptr;   ///< Its outward unit face normals.
  const Index* hull_face_begin = nullptr;        ///< Per core n_hull_faces + 1 offsets into its loops.
  const Index* hull_face_vertices = nullptr;     ///< Its face loops, counter-clockwise seen from outside.
  const Index* hull_vertex_first = nullptr;      ///< Per core: its first hull vertex.
  const Index* hull_face_first = nullptr;        ///< Per core: its first hull face.
  const Index* hull_loop_first = nullptr;        ///< Per core: its first entry of hull_face_vertices.
  const T* hull_volume = nullptr;                ///< Per core: the hull's volume, m^3.
  Index n_cores = 0;                             ///< Number of cores.

  /// Core c as the narrow phase reads it (pointers into the concatenated arrays).
  ICEDEM_HD CoreView<T> core(Index c) const {
    CoreView<T> v;
    v.vertices = vertices + vertex_first[c];
    v.n_vertices = vertex_first[c + 1] - vertex_first[c];
    v.face_normals = face_normals + face_first[c];
    v.face_offsets = face_offsets + face_first[c];
    v.n_faces = face_first[c + 1] - face_first[c];
    v.face_begin = face_begin + face_first[c] + c;
    v.face_vertices = face_vertices + loop_first[c];
    v.edge_a = edge_a + edge_first[c];
    v.edge_b = edge_b + edge_first[c];
    v.edge_left = edge_left + edge_first[c];
    v.edge_right = edge_right + edge_first[c];
    v.n_edges = edge_first[c + 1] - edge_first[c];
    return v;
  }
};

/// The arrays of a PolyhedronTableView in vectors of Vec (shapes::TabledShape's Columns).
template <class T, template <class> class Vec>
struct PolyhedronColumns {
  Vec<math::Vec3<T>> vertices, face_normals;
  Vec<T> face_offsets;
  Vec<Index> face_begin, face_vertices, edge_a, edge_b, edge_left, edge_right;
  Vec<Index> vertex_first, face_first, loop_first, edge_first;
  Vec<T> radius, volume;
  Vec<math::Vec3<T>> unit_moments;
  Vec<T> reach;
  Vec<math::Vec3<T>> hull_vertices, hull_normals;
  Vec<Index> hull_face_begin, hull_face_vertices, hull_vertex_first, hull_face_first, hull_loop_first;
  Vec<T> hull_volume;

  /// f(mine, other's) for every array, in declaration order.
  template <class Other, class F>
  void zip(Other& o, F&& f) const {
    f(vertices, o.vertices);
    f(face_normals, o.face_normals);
    f(face_offsets, o.face_offsets);
    f(face_begin, o.face_begin);
    f(face_vertices, o.face_vertices);
    f(edge_a, o.edge_a);
    f(edge_b, o.edge_b);
    f(edge_left, o.edge_left);
    f(edge_right, o.edge_right);
    f(vertex_first, o.vertex_first);
    f(face_first, o.face_first);
    f(loop_first, o.loop_first);
    f(edge_first, o.edge_first);
    f(radius, o.radius);
    f(volume, o.volume);
    f(unit_moments, o.unit_moments);
    f(reach, o.reach);
    f(hull_vertices, o.hull_vertices);
    f(hull_normals, o.hull_normals);
    f(hull_face_begin, o.hull_face_begin);
    f(hull_face_vertices, o.hull_face_vertices);
    f(hull_vertex_first, o.hull_vertex_first);
    f(hull_face_first, o.hull_face_first);
    f(hull_loop_first, o.hull_loop_first);
    f(hull_volume, o.hull_volume);
  }

  /// The view of these arrays; raw(vector) gives a vector's data pointer.
  template <class Raw>
  PolyhedronTableView<T> view(Raw&& raw) const {
    PolyhedronTableView<T> v;
    v.vertices = raw(vertices);
    v.face_normals = raw(face_normals);
    v.face_offsets = raw(face_offsets);
    v.face_begin = raw(face_begin);
    v.face_vertices = raw(face_vertices);
    v.edge_a = raw(edge_a);
    v.edge_b = raw(edge_b);
    v.edge_left = raw(edge_left);
    v.edge_right = raw(edge_right);
    v.vertex_first = raw(vertex_first);
    v.face_first = raw(face_first);
    v.loop_first = raw(loop_first);
    v.edge_first = raw(edge_first);
    v.radius = raw(radius);
    v.volume = raw(volume);
    v.unit_moments = raw(unit_moments);
    v.reach = raw(reach);
    v.hull_vertices = raw(hull_vertices);
    v.hull_normals = raw(hull_normals);
    v.hull_face_begin = raw(hull_face_begin);
    v.hull_face_vertices = raw(hull_face_vertices);
    v.hull_vertex_first = raw(hull_vertex_first);
    v.hull_face_first = raw(hull_face_first);
    v.hull_loop_first = raw(hull_loop_first);
    v.hull_volume = raw(hull_volume);
    v.n_cores = static_cast<Index>(radius.size());
    return v;
  }
};

/// A dilated convex polyhedron (DESIGN.md sec. 4: broken ice): the core of table entry
/// `Geometry::core`, in the body frame of its dilated body (the dilated centroid at the origin,
/// the principal axes as x, y, z), Minkowski-summed with a sphere of the entry's radius r.
///
/// The dilation radius lives in the table, not in the row: the body frame (the dilated body's
/// centroid and principal axes) depends on r, so a row with an r of its own would put the mass
/// frame off its core. K = max_contacts_per_pair points per pair, the deepest kept and the rest
/// counted (polyhedron_contacts: two hexagonal floes face on, turned 30 degrees, touch in the 12
/// crossings of their edges). Walls meet the dilated core itself (wall_features,
/// polyhedron_triangle_contacts): core vertices on the mesh's faces, core edges on its edges,
/// mesh vertices and edges in the core's faces and edges, each point keyed by its feature pair
/// with its own history slot, K slots per wall row; coplanar triangles act as one face and a
/// shared edge or vertex is found once (engine/wall_pass.hpp's mesh of the element's rows). Its
/// water is the
/// core's faces moved out by r (the buoyant hull), its buoyancy scaled by V / V_hull: exact at
/// a level draft of a prism floe and at full submersion (the model; the rounded edges'
/// deficit is spread over the hull).
template <class T, int K = 16>
struct DilatedPolyhedron {
  using scalar = T;
  /// The row of an element: the index of its table entry.
  struct Geometry {
    Index core;
  };
  static constexpr int max_contacts_per_pair = K;
  static constexpr bool oriented = true;
  /// Walls meet the core's features (wall_contacts), K keyed slots per wall row: a triangle and a
  /// convex face lying on it touch in at most the face's corners inside the triangle, the
  /// triangle's 3 corners inside the face and the 6 crossings of its 3 edges with the face's
  /// boundary (a line crosses a convex loop twice); on a flat mesh only the corners count (its
  /// edges are no features), 6 to 8 for the Voronoi floes of geometry/floe_field.hpp. The K = 16
  /// of the pairs covers a hexagonal floe on a convex facet (6 + 3 + 6), the deepest kept beyond.
  static constexpr bool wall_features = true;

  using TableView = PolyhedronTableView<T>;
  template <template <class> class Vec>
  using Columns = PolyhedronColumns<T, Vec>;

  /// The host table: cores added one by one (add), then handed to
  /// Simulation::set_shape_table.
  struct Table : Columns<HostVector> {
    /// Appends a core framed by geometry::frame_core (geometry/core_table.hpp): its packed arrays
    /// in the body frame, its radius, dilated volume, principal moments per unit density,
    /// bounding radius and buoyant hull. Read by member name: a law never includes geometry.
    /// Returns the row of an element of this core.
    template <class Framed>
    Geometry add(const Framed& f) {
      auto& c = *this;
      if (c.vertex_first.empty()) {
        for (auto* first : {&c.vertex_first, &c.face_first, &c.loop_first, &c.edge_first, &c.hull_vertex_first,
                            &c.hull_face_first, &c.hull_loop_first})
          first->push_back(0);
      }
      const Index core = static_cast<Index>(c.radius.size());
      auto v3 = [](const auto& p) { return math::Vec3<T>{T(p.x), T(p.y), T(p.z)}; };
      for (const auto& p : f.core.vertices) c.vertices.push_back(v3(p));
      for (const auto& n : f.core.face_normals) c.face_normals.push_back(v3(n));
      for (const double d : f.core.face_offsets) c.face_offsets.push_back(T(d));
      c.face_begin.insert(c.face_begin.end(), f.core.face_begin.begin(), f.core.face_begin.end());
      c.face_vertices.insert(c.face_vertices.end(), f.core.face_vertices.begin(), f.core.face_vertices.end());
      c.edge_a.insert(c.edge_a.end(), f.core.edge_a.begin(), f.core.edge_a.end());
      c.edge_b.insert(c.edge_b.end(), f.core.edge_b.begin(), f.core.edge_b.end());
      c.edge_left.insert(c.edge_left.end(), f.core.edge_left.begin(), f.core.edge_left.end());
      c.edge_right.insert(c.edge_right.end(), f.core.edge_right.begin(), f.core.edge_right.end());
      c.vertex_first.push_back(static_cast<Index>(c.vertices.size()));
      c.face_first.push_back(static_cast<Index>(c.face_normals.size()));
      c.loop_first.push_back(static_cast<Index>(c.face_vertices.size()));
      c.edge_first.push_back(static_cast<Index>(c.edge_a.size()));
      c.radius.push_back(T(f.radius));
      c.volume.push_back(T(f.volume));
      c.unit_moments.push_back(v3(f.unit_moments));
      c.reach.push_back(T(f.bounding_radius));
      for (const auto& p : f.hull.vertices) c.hull_vertices.push_back(v3(p));
      for (const auto& n : f.hull.face_normals) c.hull_normals.push_back(v3(n));
      c.hull_face_begin.insert(c.hull_face_begin.end(), f.hull.face_begin.begin(), f.hull.face_begin.end());
      c.hull_face_vertices.insert(c.hull_face_vertices.end(), f.hull.face_vertices.begin(), f.hull.face_vertices.end());
      c.hull_vertex_first.push_back(static_cast<Index>(c.hull_vertices.size()));
      c.hull_face_first.push_back(static_cast<Index>(c.hull_normals.size()));
      c.hull_loop_first.push_back(static_cast<Index>(c.hull_face_vertices.size()));
      c.hull_volume.push_back(T(f.hull_volume));
      return Geometry{core};
    }
    /// The view of the table on the host (tests, and the engine's radii and masses).
    TableView view() const {
      return Columns<HostVector>::view([](const auto& v) { return v.data(); });
    }
    using Columns<HostVector>::view;
  };

  ICEDEM_HD static bool valid_row(const TableView& t, const Geometry& g) { return g.core < t.n_cores; }

  /// Largest distance of the dilated body from its centroid: the core's farthest vertex + r, m.
  ICEDEM_HD static T bounding_radius(const TableView& t, const Geometry& g) { return t.reach[g.core]; }

  /// Exact for the dilated body (geometry::dilated_mass_properties at table building, per unit
  /// density): mass rho V and the principal moments rho I_unit, kg and kg m^2.
  static MassProperties<T, true> mass_properties(const TableView& t, const Geometry& g, T rho) {
    return {rho * t.volume[g.core], t.unit_moments[g.core] * rho};
  }

  /// Contact points of a with b (polyhedron_contacts: keyed feature pairs, ascending keys, the
  /// K deepest kept; skipped where polyhedra_apart proves the pair apart, with the same
  /// result), each with its unit normal from a toward b. Cores that intersect emit
  /// nothing: a deep overlap, beyond r_a + r_b, that no step of a stable run reaches. Returns
  /// what the run guard watches (PairStatus): the cores intersecting, the points dropped beyond
  /// K, and the deepest kept point's overlap over the smaller dilation radius (dimensionless).
  template <class Emit>
  ICEDEM_HD static PairStatus<T> pair_contacts(const TableView& t, const Body<T, Geometry>& a,
                                               const Body<T, Geometry>& b, Emit&& emit) {
    const T m_eff = a.mass * b.mass / (a.mass + b.mass);
    const T ra = t.radius[a.geometry.core], rb = t.radius[b.geometry.core];
    const CoreView<T> ca = t.core(a.geometry.core), cb = t.core(b.geometry.core);
    const Pose<T> pa{a.x, a.q}, pb{b.x, b.q};
    // Most candidate pairs, within the skin of each other, do not touch: the ship in broken ice's (its default
    // field, 1.16 s) are 60 a step, 0.33 of them touching. For a pair apart the full scan emits and drops nothing
    // and finds the cores apart, which is the default status; polyhedra_apart proves 98 % of that run's pairs apart
    // at about 1/200 of the scan's cost (some 0.1 us against 20 us a pair), and either way the status goes
    // through the lines below, bit for bit (its distance, 0 when skipped, is not read here).
    PolyhedronContactStatus<T> s;
    if (!polyhedra_apart(ca, pa, ra, t.reach[a.geometry.core], cb, pb, rb, t.reach[b.geometry.core]))
      s = polyhedron_contacts<K>(ca, pa, ra, cb, pb, rb, m_eff, emit);
    PairStatus<T> out;
    out.depth = s.max_overlap / (ra < rb ? ra : rb);
    out.dropped = static_cast<std::uint32_t>(s.dropped);
    out.intersecting = s.intersecting ? 1u : 0u;
    return out;
  }

  /// Contact points of body b with wall triangle (ta, tb, tc) (world, m) of `mesh`
  /// (polyhedron_triangle_contacts: keyed feature pairs, ascending keys, the K deepest kept),
  /// each with its unit normal from the core toward the wall, R* = r and the element's mass.
  /// Returns the row's PairStatus as pair_contacts does (depth over r).
  template <class Mesh, class Emit>
  ICEDEM_HD static PairStatus<T> wall_contacts(const TableView& t, const Body<T, Geometry>& b, const math::Vec3<T>& ta,
                                               const math::Vec3<T>& tb, const math::Vec3<T>& tc, const Mesh& mesh,
                                               Emit&& emit) {
    const T r = t.radius[b.geometry.core];
    // A triangle beyond the bounding radius (the core's farthest vertex + r) touches nothing: most
    // of a floe's candidate rows, within it + the skin.
    const math::Vec3<T> c = closest_point_on_triangle(b.x, ta, tb, tc).point;
    if (!(math::norm2(c - b.x) < t.reach[b.geometry.core] * t.reach[b.geometry.core])) return PairStatus<T>{};
    // Then the separating axes of polyhedron_triangle_apart, which find the status the full scan would.
    const CoreView<T> core = t.core(b.geometry.core);
    const Pose<T> pose{b.x, b.q};
    if (polyhedron_triangle_apart(core, pose, r, t.reach[b.geometry.core], ta, tb, tc)) return PairStatus<T>{};
    const PolyhedronWallStatus<T> s = polyhedron_triangle_contacts<K>(core, pose, r, b.mass, ta, tb, tc, mesh, emit);
    PairStatus<T> out;
    out.depth = s.max_overlap / r;
    out.dropped = static_cast<std::uint32_t>(s.dropped);
    out.intersecting = s.intersecting ? 1u : 0u;
    return out;
  }

  /// The body's volume over its buoyant hull's, dimensionless.
  ICEDEM_HD static T buoyancy_scale(const TableView& t, const Geometry& g) {
    return t.volume[g.core] / t.hull_volume[g.core];
  }

  /// The hull's faces below z = level, each clipped there (Sutherland & Hodgman 1974, the
  /// clipped polygon's fan summed as its vertices arrive): area m^2, outward unit normal,
  /// centroid m.
  template <class Emit>
  ICEDEM_HD static void wetted_faces(const TableView& t, const Body<T, Geometry>& b, T level, Emit&& emit) {
    const Index c = b.geometry.core;
    const math::Vec3<T>* v = t.hull_vertices + t.hull_vertex_first[c];
    const Index* loops = t.hull_face_vertices + t.hull_loop_first[c];
    const Index* begin = t.hull_face_begin + t.hull_face_first[c] + c;
    const Index n_faces = t.hull_face_first[c + 1] - t.hull_face_first[c];
    for (Index f = 0; f < n_faces; ++f) {
      const math::Vec3<T> wn = math::rotate(b.q, t.hull_normals[t.hull_face_first[c] + f]);
      const Index lo = begin[f], hi = begin[f + 1];
      math::Vec3<T> first{}, last{}, moment{};
      int m = 0;
      T area = T(0);
      auto put = [&](const math::Vec3<T>& p) {
        if (m >= 2) {
          const T ak = T(0.5) * math::dot(math::cross(last - first, p - first), wn);
          area += ak;
          moment += (first + last + p) * (ak / T(3));
        }
        if (m == 0) first = p;
        last = p;
        ++m;
      };
      for (Index k = lo; k < hi; ++k) {
        const math::Vec3<T> p = b.x + math::rotate(b.q, v[loops[k]]);
        const math::Vec3<T> q = b.x + math::rotate(b.q, v[loops[k + 1 < hi ? k + 1 : lo]]);
        const bool p_in = p.z <= level, q_in = q.z <= level;
        if (p_in) put(p);
        if (p_in != q_in) put(p + (q - p) * ((level - p.z) / (q.z - p.z)));
      }
      if (m >= 3 && area > T(0)) emit(area, wn, moment / area);
    }
  }
};
static_assert(Shape<DilatedPolyhedron<double>>);
static_assert(TabledShape<DilatedPolyhedron<double>>);

}  // namespace icedem::shapes
