// SPDX-License-Identifier: MIT
// Contract of an element shape: the element's geometry row, its mass properties, its bounding
// radius for the broad phase and its narrow phase.
#pragma once

#include <concepts>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/macros.hpp"
#include "icedem/math/quat.hpp"

namespace icedem::shapes {

/// Mass and moments of inertia of one element: the scalar moment about any axis through the
/// centroid (a sphere), or the principal moments in the body frame (an oriented shape, whose
/// body frame is its principal frame with the centroid at the origin). kg, kg m^2.
template <class T, bool Oriented>
struct MassProperties {
  T mass;
  std::conditional_t<Oriented, math::Vec3<T>, T> inertia;
};

/// What the narrow phase reads of one element: centroid x (m), orientation q (body to world;
/// the identity for shapes that are not oriented), the shape's geometry row and the mass (kg).
template <class T, class Geometry>
struct Body {
  math::Vec3<T> x;
  math::Quat<T> q;
  Geometry geometry;
  T mass;
};

/// What the narrow phase of one pair found beside its points, for the run guard (Health,
/// engine/results.hpp): written per pair and step by a shape of several points per pair
/// (engine/passes.hpp element_contacts), reduced at the guard's checks. A shape whose
/// pair_contacts returns nothing reports the default: nothing seen.
template <class T>
struct PairStatus {
  /// The deepest emitted point's overlap over the smaller dilation radius, (ra + rb - d) /
  /// min(ra, rb) with d the cores' distance at that point (m) and ra, rb the radii (m);
  /// dimensionless, 0 when apart. At 1 one core's surface reaches the other's dilated surface
  /// (equal radii), at (ra + rb) / min(ra, rb) the cores touch.
  T depth = T(0);
  std::uint32_t dropped = 0;       ///< touching feature pairs beyond the K kept (the shallowest), not emitted
  std::uint32_t intersecting = 0;  ///< 1: the cores intersect, no point was emitted (the contact is lost)
};

/// The table view of a shape without a table (a sphere, the test rounded box): nothing.
struct NoTable {};

/// The host vectors a shape's table is held in before the engine uploads it.
template <class U>
using HostVector = std::vector<U>;

/// A shape with a table: host data shared by all its elements (a polyhedron's packed convex
/// cores), which a geometry row names by index. `S::template Columns<Vec>` holds the table's
/// arrays in vectors of Vec (HostVector on the host, the backend's vector in the engine), with
/// `a.zip(b, f)` calling f(a's array, b's array) for each array in a fixed order (the upload,
/// the checkpoint's fingerprint by content) and `a.view(raw)` the trivially copyable
/// `S::TableView` of plain pointers and counts (raw(vector) -> its data pointer), which the
/// engine hands to every function below that a kernel calls, the same on host and GPU.
/// `S::Table` (a Columns<HostVector>) is what the user builds and Simulation::set_shape_table
/// takes; `S::valid_row(view, g)` says whether a row names an entry of the table.
template <class S>
concept TabledShape = requires {
  typename S::Table;
  typename S::TableView;
}
&&std::is_trivially_copyable_v<typename S::TableView>&& requires(const typename S::TableView& t,
                                                                 const typename S::Geometry& g) {
  { S::valid_row(t, g) } -> std::convertible_to<bool>;
};

/// The view a shape's functions take: its TableView, or NoTable.
template <class S>
struct TableViewOf {
  using type = NoTable;
};
template <TabledShape S>
struct TableViewOf<S> {
  using type = typename S::TableView;
};
template <class S>
using table_view_t = typename TableViewOf<S>::type;

/// A Shape names its scalar, its per-element geometry row (`Geometry`; the radius itself, a T,
/// for spheres, which the engine then stores once), the most contact points one pair can have
/// (`max_contacts_per_pair`: 1 for spheres, several for boxes and polyhedra, each point with its
/// own history slot keyed by a feature key), whether it carries an orientation (`oriented`:
/// the engine then stores a quaternion and the principal inertia, and steps it with an
/// OrientedIntegrator), and gives the mass properties and the bounding radius of a geometry row.
/// The narrow phase: `pair_contact(xi, ri, mi, xj, rj, mj)` for one point per pair, or
/// `pair_contacts(Body, Body, emit)` calling emit(key, ContactGeometry, point) for each
/// touching point, in a fixed order (engine/passes.hpp), and returning void or the pair's
/// PairStatus (for the run guard: cores intersecting, points beyond K). An oriented shape also
/// gives its wall spheres (`wall_contact_spheres`, below) or its wall contacts (`wall_features`,
/// `wall_contacts`, below) and its water: `wetted_faces(Body, level, emit)`
/// calling emit(area, outward normal, centroid) for each face of its buoyant hull below the
/// surface, and `buoyancy_scale(row)`, its volume over the hull's (water/water.hpp PanelWater).
/// A TabledShape takes its table view first in each of these (`bounding_radius(view, row)`,
/// `pair_contacts(view, Body, Body, emit)`, ...); the engine calls them all through the
/// `*_of<S>(view, ...)` functions below, which drop the view (a NoTable) for the others.
template <class S>
concept Shape = requires {
  typename S::scalar;
  typename S::Geometry;
  { S::max_contacts_per_pair } -> std::convertible_to<int>;
  { S::oriented } -> std::convertible_to<bool>;
}
&&(requires(const typename S::Geometry& g, typename S::scalar rho) {
  { S::bounding_radius(g) } -> std::convertible_to<typename S::scalar>;
  { S::mass_properties(g, rho) } -> std::same_as<MassProperties<typename S::scalar, S::oriented>>;
} ||
   (TabledShape<S> && requires(const table_view_t<S>& t, const typename S::Geometry& g, typename S::scalar rho) {
     { S::bounding_radius(t, g) } -> std::convertible_to<typename S::scalar>;
     { S::mass_properties(t, g, rho) } -> std::same_as<MassProperties<typename S::scalar, S::oriented>>;
   }));

/// Bounding radius of row g, m (the broad phase).
template <class S>
ICEDEM_HD typename S::scalar bounding_radius_of(const table_view_t<S>& t, const typename S::Geometry& g) {
  if constexpr (TabledShape<S>)
    return S::bounding_radius(t, g);
  else
    return S::bounding_radius(g);
}
/// Mass properties of row g at density rho (kg/m^3), host.
template <class S>
MassProperties<typename S::scalar, S::oriented> mass_properties_of(const table_view_t<S>& t,
                                                                   const typename S::Geometry& g,
                                                                   typename S::scalar rho) {
  if constexpr (TabledShape<S>)
    return S::mass_properties(t, g, rho);
  else
    return S::mass_properties(g, rho);
}
/// The contact points of a pair of bodies (Shape::pair_contacts) and the pair's PairStatus: the
/// shape's where its pair_contacts returns one, else the default.
template <class S, class BodyA, class Emit>
ICEDEM_HD PairStatus<typename S::scalar> pair_contacts_of(const table_view_t<S>& t, const BodyA& a, const BodyA& b,
                                                          Emit&& emit) {
  using Status = PairStatus<typename S::scalar>;
  if constexpr (TabledShape<S>) {
    if constexpr (std::is_same_v<decltype(S::pair_contacts(t, a, b, emit)), Status>) {
      return S::pair_contacts(t, a, b, emit);
    } else {
      S::pair_contacts(t, a, b, emit);
      return Status{};
    }
  } else {
    if constexpr (std::is_same_v<decltype(S::pair_contacts(a, b, emit)), Status>) {
      return S::pair_contacts(a, b, emit);
    } else {
      S::pair_contacts(a, b, emit);
      return Status{};
    }
  }
}
/// The wall spheres of a body (Shape::wall_contact_spheres).
template <class S, class BodyT, class Emit>
ICEDEM_HD void wall_contact_spheres_of(const table_view_t<S>& t, const BodyT& b, Emit&& emit) {
  if constexpr (TabledShape<S>)
    S::wall_contact_spheres(t, b, emit);
  else
    S::wall_contact_spheres(b, emit);
}
/// The wetted faces of a body's hull below z = level, m (Shape::wetted_faces).
template <class S, class BodyT, class Emit>
ICEDEM_HD void wetted_faces_of(const table_view_t<S>& t, const BodyT& b, typename S::scalar level, Emit&& emit) {
  if constexpr (TabledShape<S>)
    S::wetted_faces(t, b, level, emit);
  else
    S::wetted_faces(b, level, emit);
}
/// The body's volume over its hull's (Shape::buoyancy_scale), dimensionless.
template <class S>
ICEDEM_HD typename S::scalar buoyancy_scale_of(const table_view_t<S>& t, const typename S::Geometry& g) {
  if constexpr (TabledShape<S>)
    return S::buoyancy_scale(t, g);
  else
    return S::buoyancy_scale(g);
}

/// Spheres through which a shape meets wall triangles (`S::wall_spheres`, emitted by
/// `S::wall_contact_spheres(Body, emit(key, centre, radius))`): 1 for a sphere (itself); a
/// rounded box's corners. Each meets the mesh as a sphere does (closest point, one contact
/// across shared edges), with its own history slot per wall row.
template <class S>
constexpr int wall_spheres_of() {
  if constexpr (requires { S::wall_spheres; })
    return S::wall_spheres;
  else
    return 1;
}

/// Whether a shape meets wall triangles by its own features (`S::wall_features` true, the contact
/// points of `S::wall_contacts(view, Body, a, b, c, mesh, emit)`: a polyhedron's vertices, edges
/// and faces against the triangle's and the mesh's, shapes/polyhedron_wall.hpp) instead of wall
/// spheres. Its rows then hold max_contacts_per_pair keyed history slots (neighbor::KeyedHistory).
template <class S>
constexpr bool wall_features_of() {
  if constexpr (requires { S::wall_features; })
    return S::wall_features;
  else
    return false;
}
/// History slots per element-wall row: the shape's K keyed slots when it meets walls by its
/// features, else one per wall sphere.
template <class S>
constexpr int wall_slots_of() {
  if constexpr (wall_features_of<S>())
    return S::max_contacts_per_pair;
  else
    return wall_spheres_of<S>();
}
/// The contact points of a body with wall triangle (a, b, c) of `mesh` (Shape::wall_contacts),
/// and the row's PairStatus.
template <class S, class BodyT, class V, class Mesh, class Emit>
ICEDEM_HD PairStatus<typename S::scalar> wall_contacts_of(const table_view_t<S>& t, const BodyT& body, const V& a,
                                                          const V& b, const V& c, const Mesh& mesh, Emit&& emit) {
  if constexpr (TabledShape<S>)
    return S::wall_contacts(t, body, a, b, c, mesh, emit);
  else
    return S::wall_contacts(body, a, b, c, mesh, emit);
}

}  // namespace icedem::shapes
