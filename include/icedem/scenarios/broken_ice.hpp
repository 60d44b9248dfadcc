// SPDX-License-Identifier: MIT
// Broken ice as dilated polyhedra (source paper sec. 2.2 and 3.2): the Voronoi floes, water and
// contacts every broken-ice scenario shares (broken_ice::), and the floes drifting in a current
// against a conical platform leg (BrokenIceCone), their load on the structure.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/engine/run.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/geometry/convex_core.hpp"
#include "icedem/geometry/core_table.hpp"
#include "icedem/geometry/floe_field.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/params.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/probes/checkpoints.hpp"
#include "icedem/probes/frames.hpp"
#include "icedem/probes/guard.hpp"
#include "icedem/probes/progress.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"

namespace icedem::scenarios {

/// The floes, the water and the contacts that every broken-ice scenario shares (the cone in a
/// current, the ship in still water): their parameters, checks and the pieces of a build. A
/// field of Voronoi floes (geometry/floe_field.hpp) over x in [x0, x0 + length] and |y| <=
/// width / 2, each a prism core dilated by a sphere of radius r (shapes::DilatedPolyhedron)
/// floating at its draft; the structure is a triangle mesh of steel. Floes are rigid: they
/// slide, turn, ride up and pile, never break.
namespace broken_ice {

/// The ice, the water and the contact law, keys at the level of the scenario that holds them.
/// The field's length and width are the scenario's (their meaning, along a drift or a course,
/// and their defaults differ); the functions below take them beside these. The defaults are a
/// model-basin field: 5 cm ice, 0.2 m floes, 60 % cover.
struct IceParams {
  // the floes
  double thickness = 0.05;        ///< floe thickness h (the dilated floe's, core h - 2 r), m
  double floe_size = 0.2;         ///< square root of the mean Voronoi cell area, m
  double concentration = 0.6;     ///< dilated floe area over field area, -
  double dilation_ratio = 0.1;    ///< dilation radius r over h, -
  int lloyd = 3;                  ///< Lloyd iterations of the Voronoi seeds (0: Poisson-Voronoi cells)
  std::uint64_t seed = 1;         ///< seed of the field's std::mt19937_64
  double ice_density = 910.0;     ///< kg/m^3 (REFERENCE.md: first-year ice 900-920)
  double water_density = 1025.0;  ///< kg/m^3
  double drag_coefficient = 0.5;  ///< pressure drag C_d of a face moving into the water, - (Lu et al. 2011: 0.5-1)
  double skin_friction = 0.004;   ///< skin friction C_w on wetted faces, - (McPhee 1980: 0.003-0.006)
  /// Normal spring of one contact point (linear spring-dashpot), N/m. A number of the model,
  /// not of ice: stiff enough that a floe meeting the structure at the scenario's speed U sinks
  /// into it by U sqrt(m / kn) (about 0.13 r for the cone's defaults, 0.33 r for the ship's),
  /// below r / 2 (check_field), well before the cores would meet.
  double contact_stiffness = 1e5;
  double ice_friction = 0.1;         ///< ice-ice Coulomb coefficient, - (REFERENCE.md: 0.05-0.3)
  double ice_restitution = 0.3;      ///< ice-ice and ice-structure, -
  double structure_friction = 0.12;  ///< ice-steel, - (REFERENCE.md: 0.1-0.15)

  /// The floes' keys (call first; the scenario's field_length and field_width follow).
  template <class V>
  void describe_floes(V& v) {
    v("thickness", thickness, "m", io::above(0.0).upto(10.0), "floe thickness h");
    v("floe_size", floe_size, "m", io::above(0.0), "square root of the mean Voronoi cell area");
    v("concentration", concentration, "-", io::above(0.0).upto(1.0), "ice concentration (dilated floe area / field)");
    v("dilation_ratio", dilation_ratio, "-", io::above(0.0).below(0.5), "dilation radius r / h");
    v("lloyd", lloyd, "-", io::range(0, geometry::FloeFieldParams::max_lloyd), "Lloyd iterations of the seeds");
    v("seed", seed, "-", io::range(0.0, 9007199254740992.0), "random seed of the floe field");
  }
  /// The densities and the water's drag.
  template <class V>
  void describe_water(V& v) {
    v("ice_density", ice_density, "kg/m^3", io::above(0.0), "ice density");
    v("water_density", water_density, "kg/m^3", io::above(0.0), "water density");
    // Bluff bodies carry 0.5-2 (Hoerner 1965, Fluid-Dynamic Drag, ch. 3: a plate across the flow
    // 1.17, a 2D one 1.98): 10 refuses a typo before a run blows up on it, no physical value.
    v("drag_coefficient", drag_coefficient, "-", io::at_least(0.0).upto(10.0),
      "pressure drag coefficient of the faces");
    v("skin_friction", skin_friction, "-", io::at_least(0.0).below(1.0), "skin friction coefficient of the faces");
  }
  /// The contact law's keys.
  template <class V>
  void describe_contacts(V& v) {
    v("contact_stiffness", contact_stiffness, "N/m", io::above(0.0), "normal spring of one contact point");
    v("ice_friction", ice_friction, "-", io::at_least(0.0), "ice-ice friction coefficient");
    v("ice_restitution", ice_restitution, "-", io::above(0.0).upto(1.0), "coefficient of restitution");
    v("structure_friction", structure_friction, "-", io::at_least(0.0), "ice-structure friction coefficient");
  }
};

/// Dilation radius r = dilation_ratio h, m.
inline double dilation(const IceParams& p) { return p.dilation_ratio * p.thickness; }
/// Level draft of a floe, m: rho_i / rho_w h. A prism core dilated by r floats on its buoyant
/// hull (the core's faces moved out by r: the prism of the dilated footprint, h thick) with
/// buoyancy rho_w g A_hull d V / V_hull (water/water.hpp PanelWater, the shape's
/// buoyancy_scale V / V_hull); against m g = rho_i g V that is d = rho_i / rho_w h.
inline double draft(const IceParams& p) { return p.ice_density / p.water_density * p.thickness; }
/// Mass of the floes of a length x width field (m), kg: rho_i h C L W.
inline double ice_mass(const IceParams& p, double length, double width) {
  return p.ice_density * p.thickness * p.concentration * length * width;
}

/// The floe field's parameters (geometry/floe_field.hpp) in the field's own frame, x in
/// [0, length], |y| <= width / 2 (m).
inline geometry::FloeFieldParams field_params(const IceParams& p, double length, double width) {
  geometry::FloeFieldParams f;
  f.length = length;
  f.width = width;
  f.thickness = p.thickness;
  f.concentration = p.concentration;
  f.floe_area = p.floe_size * p.floe_size;
  f.dilation = dilation(p);
  f.lloyd = p.lloyd;
  f.seed = p.seed;
  return f;
}

/// The field's checks that no single range can express, refused (io::ParameterError naming the
/// key and its allowed range) before any work: floes large enough for their dilation, a floe
/// count the field generator takes, and a contact spring stiff enough for a mean floe meeting
/// the structure (`structure`, for the message) at `speed` (m/s, the key `speed_key`).
inline void check_field(const IceParams& p, double length, double width, double speed, const std::string& speed_key,
                        const std::string& structure) {
  // The floe field's own ranges (floe_area, seed count), named by the scenario's keys.
  const auto f = field_params(p, length, width);
  const double r = dilation(p), disc = math::pi<double> * r * r;
  if (!(p.concentration * f.floe_area > disc))
    io::refuse("floe_size = ", p.floe_size, " m is too small for its dilation: concentration x floe_size^2 must ",
               "exceed pi r^2 = ", disc, " m^2; allowed range (", std::sqrt(disc / p.concentration), ", inf) m");
  const double seeds = length * width / f.floe_area;
  if (!(seeds >= 2.5) || !(seeds < double(geometry::FloeFieldParams::max_seeds) + 0.5))
    io::refuse(
        "floe_size = ", p.floe_size, " m gives round(field_length x field_width / floe_size^2) = ", std::round(seeds),
        " floes; allowed range [", std::sqrt(length * width / double(geometry::FloeFieldParams::max_seeds)), ", ",
        std::sqrt(length * width / 2.5), "] m (3 to ", std::to_string(geometry::FloeFieldParams::max_seeds), " floes)");
  // A floe of the mean size meeting the structure at U sinks into it by U sqrt(m / kn) on one
  // point (the linear spring's amplitude); beyond r / 2 its core would near the wall.
  const double mass = p.ice_density * p.concentration * f.floe_area * p.thickness;
  const double sink = speed * std::sqrt(mass / p.contact_stiffness);
  if (!(sink < 0.5 * r))
    io::refuse("contact_stiffness = ", p.contact_stiffness, " N/m lets a mean floe (", mass, " kg) at ", speed_key,
               " sink ", sink, " m into the ", structure, ", not below r / 2 = ", 0.5 * r, " m; allowed range (",
               mass * std::pow(speed / (0.5 * r), 2), ", inf) N/m");
  try {
    geometry::check(f);
  } catch (const std::invalid_argument& e) {
    io::refuse("floe field: ", e.what());
  }
}

/// The floe field of a length x width field (m); refuses one whose dilated floes would overlap
/// at the start.
///
/// How the floes are kept apart: make_floe_field shrinks each Voronoi cell (area A, perimeter
/// P) about its centroid by the s in (0, 1] that solves s^2 A + s P r + pi r^2 = C A, so the
/// dilated footprints cover the fraction C of the field, and reports each core's clearance,
/// the smallest (1 - s) d_e - r over the cell's edges e (d_e: the edge's distance from the
/// centroid). A clearance >= 0 puts the dilated floe inside its own convex cell, and cells do
/// not overlap: no two floes touch at the start. A concentration near 1 leaves too little room
/// for r and is refused here, naming concentration.
inline geometry::FloeField field(const IceParams& p, double length, double width) {
  geometry::FloeField f;
  try {
    f = geometry::make_floe_field(field_params(p, length, width));
  } catch (const std::runtime_error& e) {
    io::refuse("floe field: ", e.what());
  }
  if (f.min_clearance < 0)
    io::refuse("concentration = ", p.concentration, " leaves a dilated floe outside its Voronoi cell (clearance ",
               std::to_string(f.min_clearance),
               " m < 0), so floes would overlap at the start; lower the concentration or "
               "dilation_ratio (allowed: concentrations whose every floe clears its cell)");
  return f;
}

/// One floe as the builder places it: its table row, its dilated centroid (m) and orientation
/// (body to world) floating at its draft.
template <class Geometry>
struct Floe {
  Geometry row;
  math::Vec3<double> position;
  math::Quat<double> orientation;
};
/// The floes' table and their poses.
template <class Shape>
struct Floes {
  typename Shape::Table table;
  std::vector<Floe<typename Shape::Geometry>> floes;
  double min_clearance = 0;  ///< m, see field()
};

/// Contact-pair candidates per floe that the memory estimate allows: a floe packed among others
/// in a plane touches about 6, 3 pairs each counted once; the default runs of `broken_ice_cone`
/// (30 floes) and `ship_broken_ice` (29) held at most 2.50 and 2.17 per floe at ten samples over
/// their runs.
inline constexpr double pairs_per_floe = 3;
/// Element-wall rows per floe near the structure that the estimate allows: one per triangle
/// within a floe's reach; the default ship run held 848 rows for its 29 floes (29.2 each, all
/// of them alongside the 2.4 m hull by then), the cone 133 for 30.
inline constexpr double wall_rows_per_near_floe = 32;

/// Bytes of one floe's row of the shape's table (a DilatedPolyhedron's core, its buoyant hull and
/// per-core constants), those of a regular hexagonal prism: a planar Voronoi tessellation's mean
/// cell has 6 sides (Euler's formula with three cells at each vertex), and Lloyd's iterations
/// make the cells near hexagons (geometry/floe_field.hpp). Independent of size.
template <class Shape>
double floe_table_bytes(const IceParams& p) {
  std::vector<geometry::Point2> hexagon;
  for (int k = 0; k < 6; ++k) {
    const double a = k * math::pi<double> / 3;
    hexagon.push_back({std::cos(a), std::sin(a)});
  }
  const double core = std::max(p.thickness - 2 * dilation(p), 0.0) + 0.1;
  typename Shape::Table table;
  table.add(geometry::frame_core(geometry::convex_hull(geometry::extrude(hexagon, -core / 2, core / 2).vertices),
                                 dilation(p)));
  return shape_table_bytes(table);
}

/// The host bytes per floe of the field's build that ModelCounts leaves out: its Voronoi cell
/// and shrunk core (FloeCell, each a hexagon of Point2 on average), the framed floe the builder
/// hands to add_element (Floe), and Boost.Polygon's diagram while it is drawn (about 200 B per
/// seed: FloeFieldParams::max_seeds).
template <class Shape>
inline constexpr double floe_build_bytes = double(sizeof(geometry::FloeCell) + 12 * sizeof(geometry::Point2) +
                                                  sizeof(Floe<typename Shape::Geometry>)) +
                                           200.0;

/// Refuses, before its Voronoi diagram is drawn, a field of length x width (m) whose model in a
/// Simulation of type Sim would not fit the host's available memory or, in a CUDA build, the
/// GPU's free memory (engine/memory.hpp): round(length x width / floe_size^2) floes with the
/// columns of SimulationColumnBytes<Sim>, pairs_per_floe pairs and a table row each
/// (floe_table_bytes), wall_rows_per_near_floe wall rows for each floe near the structure (a
/// mesh of triangles whose plan box the floes cover, at most all of them), and the build's host
/// copies. Throws io::ParameterError naming the field's size and floe_size.
template <class Sim>
void check_field_memory(const IceParams& p, double length, double width, const geometry::TriangleMesh& structure,
                        std::optional<double> host = available_host_bytes(),
                        std::optional<double> device = available_device_bytes()) {
  using Shape = typename Sim::Shape;
  const double area = p.floe_size * p.floe_size;
  const double n = std::round(length * width / area);
  // The floes near the structure: those over its plan (x, y) box widened by a floe on every side.
  double near = 0;
  if (!structure.vertices.empty()) {
    const auto box = geometry::bounding_box(structure);
    near = std::min(n, (box.hi.x - box.lo.x + 2 * p.floe_size) * (box.hi.y - box.lo.y + 2 * p.floe_size) / area);
  }
  const ModelCounts counts{.elements = n,
                           .pairs = pairs_per_floe * n,
                           .wall_triangles = double(structure.triangles.size()),
                           .wall_rows = wall_rows_per_near_floe * near,
                           .table_bytes = floe_table_bytes<Shape>(p) * n};
  auto e = estimate_memory_of<SimulationColumnBytes<Sim>>(counts, columns_in_host_memory);
  e.host_bytes += floe_build_bytes<Shape> * n;
  char what[200];
  std::snprintf(what, sizeof what, "a field of %.6g m x %.6g m holds about %.3g floes of floe_size %.6g m", length,
                width, n, p.floe_size);
  require_memory<io::ParameterError>(
      e, what, "make the field smaller or the floes larger (floe_size): the count goes as length x width / floe_size^2",
      host, device);
}

/// Frames every floe of `f` (geometry::frame_core: body frame, exact mass properties, buoyant
/// hull) and places it at its level draft: the core, h - 2 r thick and centred on z = 0, is
/// lifted by h / 2 - draft, so the hull's bottom lies at -draft. The field's x is shifted by
/// x0 (m).
template <class Shape>
Floes<Shape> floes(const IceParams& p, const geometry::FloeField& f, double x0) {
  Floes<Shape> out;
  out.min_clearance = f.min_clearance;
  const double r = dilation(p), lift = p.thickness / 2 - draft(p);
  for (std::size_t k = 0; k < f.cells.size(); ++k) {
    // The solid core from the prism's points by convex_hull, which drops a corner on a straight
    // line between two others: make_convex_core would refuse the two coplanar side faces such
    // a corner of a cut cell gives.
    const auto framed = geometry::frame_core(geometry::convex_hull(geometry::core_prism(f, k).vertices), r);
    out.floes.push_back({out.table.add(framed), framed.position + math::Vec3<double>{x0, 0, lift}, framed.orientation});
  }
  return out;
}

/// Water at z = 0 with the current `current` (m/s; zero: still water): panel buoyancy and drag
/// (PanelWater) of the given densities and coefficients.
template <class T>
void set_water(Settings<T>& s, const IceParams& p, const math::Vec3<T>& current) {
  s.water.enabled = true;
  s.water.density = T(p.water_density);
  s.water.drag_coefficient = T(p.drag_coefficient);
  s.water.skin_friction = T(p.skin_friction);
  s.water.current = current;
}

/// Ice: its density, friction and restitution, and a linear spring of 2 kn, so that two in
/// series (ice on ice, ice on the structure) give contact_stiffness per point.
inline contact::Material ice_material(const IceParams& p) {
  contact::Material m;
  m.name = "ice";
  m.density = p.ice_density;
  m.friction = p.ice_friction;
  m.restitution = p.ice_restitution;
  m.linear_stiffness = 2 * p.contact_stiffness;
  return m;
}

/// The materials of a build: ice, then steel of the same spring per point, and their pair's
/// friction and restitution.
struct Materials {
  unsigned ice = 0, steel = 0;
};
template <class Sim>
Materials add_materials(Sim& sim, const IceParams& p) {
  Materials m;
  m.ice = sim.add_material(ice_material(p));
  contact::Material steel = contact::steel();
  steel.linear_stiffness = 2 * p.contact_stiffness;
  m.steel = sim.add_material(steel);
  sim.set_pair(m.ice, m.steel, p.structure_friction, p.ice_restitution);
  return m;
}

/// Hands the floes' table to sim and adds every floe of `set` in material `material`, moving
/// at `velocity` (m/s) without spin.
template <class Sim, class Shape>
void add_floes(Sim& sim, Floes<Shape>&& set, unsigned material, const math::Vec3<double>& velocity) {
  using T = typename Sim::T;
  using V3 = math::Vec3<T>;
  sim.set_shape_table(std::move(set.table));
  for (const auto& f : set.floes) {
    const V3 x{T(f.position.x), T(f.position.y), T(f.position.z)};
    const math::Quat<T> q{T(f.orientation.w), T(f.orientation.x), T(f.orientation.y), T(f.orientation.z)};
    sim.add_element(x, f.row, material, V3{T(velocity.x), T(velocity.y), T(velocity.z)}, V3{}, q);
  }
}

}  // namespace broken_ice

/// A field of broken ice drifting against a cone. Coordinates as scenarios::LevelIceCone: the
/// cone axis on z through the origin, still water at z = 0, the current and the ice in +x, so
/// the ice load on the cone is positive Fx. The floes (broken_ice::) cover x in
/// [front - field_length, front], y in +-field_width / 2, and move with the current; the cone
/// is a static triangle mesh whose summed contact force is the ice load.
struct BrokenIceCone {
  /// Every parameter with default, unit and range (io/params.hpp). The defaults are a
  /// model-basin field (5 cm ice, 0.2 m floes: broken_ice::IceParams) against the model cone of
  /// LevelIceCone (D = 0.5 m, 60 deg): 30 floes, 7 min on the shared 2-core host (90761 steps).
  struct Params : broken_ice::IceParams {
    double field_length = 1.2;  ///< along the drift, m
    double field_width = 1.0;   ///< across the drift, m
    double drift_speed = 0.2;   ///< current U; the floes start drifting with it, m/s
    double gap = 0.02;          ///< field front to the cone at the floes' bottom, m
    // cone (LevelIceCone::cone_mesh)
    double diameter = 0.5;        ///< waterline diameter D, m
    double cone_angle = 60.0;     ///< from the horizontal, deg
    double neck_diameter = 0.25;  ///< m
    int segments = 48;            ///< facets around the cone
    // run
    double dt = 0.0;             ///< s; 0 = dt_safety x critical
    double dt_safety = 0.3;      ///< fraction of the critical step, -
    double sample_every = 0.01;  ///< load sampling interval, s
    double t_end = 5.0;          ///< simulated time, s
    /// VTK frame interval, s; 0 = no frames (output_dir/vtk: the floes' cores as polygons, the cone's triangles).
    double frame_every = 0.0;
    std::string output_dir = "out/broken_ice_cone";

    template <class V>
    void describe(V& v) {
      describe_floes(v);
      v("field_length", field_length, "m", io::above(0.0), "field length along the drift");
      v("field_width", field_width, "m", io::above(0.0), "field width across the drift");
      describe_water(v);
      v("drift_speed", drift_speed, "m/s", io::above(0.0).upto(10.0), "current speed U (floes start at U)");
      v("gap", gap, "m", io::at_least(0.0), "field front to the cone at the floes' bottom");
      describe_contacts(v);
      v("diameter", diameter, "m", io::above(0.0), "cone waterline diameter D");
      v("cone_angle", cone_angle, "deg", io::above(0.0).below(90.0), "cone angle from the horizontal");
      v("neck_diameter", neck_diameter, "m", io::above(0.0), "neck diameter above the cone");
      v("segments", segments, "-", io::range(8, 1024), "facets around the cone");
      v("dt", dt, "s", io::at_least(0.0), "time step (0 = automatic)");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
      v("sample_every", sample_every, "s", io::above(0.0), "load sampling interval");
      v("t_end", t_end, "s", io::above(0.0), "simulated time");
      v("frame_every", frame_every, "s", io::at_least(0.0), "VTK frame interval (0 = none)");
      v("output_dir", output_dir, "", "output folder");
    }
  };

  /// Dilation radius r, m, and level draft, m (broken_ice::dilation, draft).
  static double dilation(const Params& p) { return broken_ice::dilation(p); }
  static double draft(const Params& p) { return broken_ice::draft(p); }
  /// Cone radius at the floes' bottom, z = -draft: the widest the cone is over their height
  /// (it narrows upward to the neck), m.
  static double bottom_radius(const Params& p) {
    return p.diameter / 2 + draft(p) / std::tan(p.cone_angle * math::pi<double> / 180);
  }
  /// The field's front (its largest x), m: gap before the cone at the floes' bottom.
  static double front(const Params& p) { return -(bottom_radius(p) + p.gap); }
  /// Earliest time a floe can touch the cone, s: every dilated floe lies inside its Voronoi cell
  /// (FloeField::min_clearance >= 0, checked), hence behind the front, and drifts at U until it
  /// touches something; nothing of the cone reaches beyond bottom_radius over the floes' height.
  static double earliest_contact(const Params& p) { return p.gap / p.drift_speed; }

  /// The floe field's parameters in the field's own frame, x in [0, field_length].
  static geometry::FloeFieldParams field_params(const Params& p) {
    return broken_ice::field_params(p, p.field_length, p.field_width);
  }

  /// A cone of the LevelIceCone program's shape (its cone_mesh: pile, cone through the
  /// waterline, neck), for this field's thickness.
  static LevelIceCone::Params cone_params(const Params& p) {
    LevelIceCone::Params c;
    c.thickness = p.thickness;
    c.diameter = p.diameter;
    c.cone_angle = p.cone_angle;
    c.neck_diameter = p.neck_diameter;
    c.segments = p.segments;
    return c;
  }

  /// Checks that no single range can express; refused (io::ParameterError naming the key and its
  /// allowed range) before any work starts.
  static void check(const Params& p) {
    if (p.neck_diameter >= p.diameter)
      io::refuse("neck_diameter = ", p.neck_diameter, " m must be below diameter = ", p.diameter,
                 " m (allowed range (0, diameter))");
    if (p.field_width < p.diameter)
      io::refuse("field_width = ", p.field_width, " m is narrower than the cone diameter ", p.diameter,
                 " m; allowed range [diameter, inf)");
    if (!(earliest_contact(p) < p.t_end))
      io::refuse("the ice does not reach the structure: gap / drift_speed = ", earliest_contact(p),
                 " s is not below t_end = ", p.t_end, " s; allowed gap range [0, ", p.drift_speed * p.t_end, ") m");
    if (!(p.sample_every < p.t_end))
      io::refuse("sample_every = ", p.sample_every, " s gives no record before t_end = ", p.t_end,
                 " s; allowed range (0, ", p.t_end, ") s");
    if (p.frame_every > p.t_end)
      io::refuse("frame_every = ", p.frame_every, " s gives no frame after the first before t_end = ", p.t_end,
                 " s; allowed range (0, ", p.t_end, "] s, or 0 for no frames");
    if (p.dt > 0 && !(p.t_end / p.dt <= double(max_run_steps)))
      io::refuse("dt = ", p.dt, " s needs more steps to t_end than a run can count; allowed range [",
                 p.t_end / double(max_run_steps), ", critical] s, or 0");
    broken_ice::check_field(p, p.field_length, p.field_width, p.drift_speed, "drift_speed", "cone");
  }

  /// The floe field (broken_ice::field).
  static geometry::FloeField field(const Params& p) { return broken_ice::field(p, p.field_length, p.field_width); }

  template <class Geometry>
  using Floe = broken_ice::Floe<Geometry>;
  template <class Shape>
  using Floes = broken_ice::Floes<Shape>;
  /// The floes framed and placed at their draft, x shifted by x0 (m) (broken_ice::floes).
  template <class Shape>
  static Floes<Shape> floes(const Params& p, const geometry::FloeField& f, double x0) {
    return broken_ice::floes<Shape>(p, f, x0);
  }

  /// Water: still at z = 0 with the current U in +x, panel buoyancy and drag (PanelWater).
  template <class T>
  static Settings<T> settings(const Params& p) {
    Settings<T> s;
    s.dt = T(p.dt);
    s.dt_safety = T(p.dt_safety);
    broken_ice::set_water(s, p, math::Vec3<T>{T(p.drift_speed), 0, 0});
    return s;
  }

  /// Ice (broken_ice::ice_material).
  static contact::Material ice_material(const Params& p) { return broken_ice::ice_material(p); }

  /// Builds the floes (each drifting at U), the cone (wall 0) and the water.
  template <class Config>
  static Simulation<Config> build(const Params& p) {
    using Shape = typename Config::shape;
    io::validate(p);
    check(p);
    auto cone = LevelIceCone::cone_mesh(cone_params(p));
    broken_ice::check_field_memory<Simulation<Config>>(p, p.field_length, p.field_width, cone);
    auto set = floes<Shape>(p, field(p), front(p) - p.field_length);
    Simulation<Config> sim(settings<typename Config::scalar>(p));
    const auto m = broken_ice::add_materials(sim, p);
    broken_ice::add_floes(sim, std::move(set), m.ice, {p.drift_speed, 0, 0});
    sim.add_wall(cone, m.steel);
    sim.initialize();
    return sim;
  }

  /// Load statistics of a run: the ice load on the cone after first contact.
  struct Summary {
    std::size_t floes = 0;
    double first_contact = -1;       ///< time of the first sample with a load, s (-1: none)
    double mean_fx = 0, max_fx = 0;  ///< N, from first contact on
    double mean_fz = 0, max_fz = 0;  ///< N, from first contact on (upward positive on the cone)
    std::size_t samples = 0;         ///< samples from first contact on
    double wall_s = 0;               ///< wall time of the steps, s
    probes::GuardRecord guard;       ///< what the run guard saw without stopping (points dropped beyond K)
  };

  /// Runs to t_end writing loads.csv (t, Fx, Fy, Fz of the cone, N), params.cfg and, with
  /// frame_every, VTK frames (io::FrameWriter) into output_dir; returns the load statistics.
  template <class Sim>
  static Summary run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const fs::path dir = p.output_dir;
    probes::write_params(dir, p);
    log << "broken ice on a cone: " << sim.size() << " floes, h = " << p.thickness << " m, r = " << dilation(p)
        << " m, C = " << p.concentration << ", U = " << p.drift_speed << " m/s\n  dt = " << sim.dt() << " s (critical "
        << sim.critical_time_step() << " s, " << sim.time_step_limit() << ")\n";
    io::CsvWriter loads(dir / "loads.csv", {"t", "Fx", "Fy", "Fz"});
    Summary out;
    out.floes = sim.size();
    double sum_fx = 0, sum_fz = 0;
    probes::Every load_probe{p.sample_every, [&](Sim& s, const RunClock&) {
                               const auto load = s.wall_load(0);
                               const double t = double(s.time()), fx = double(load.force.x), fy = double(load.force.y),
                                            fz = double(load.force.z);
                               loads.row({t, fx, fy, fz});
                               if (out.first_contact < 0 && (fx != 0 || fy != 0 || fz != 0)) out.first_contact = t;
                               if (out.first_contact < 0) return;
                               ++out.samples;
                               sum_fx += fx;
                               sum_fz += fz;
                               out.max_fx = std::max(out.max_fx, fx);
                               out.max_fz = std::max(out.max_fz, fz);
                             }};
    probes::Progress progress(log, p.t_end);
    // First of the probes: a run going wrong stops before that step's records, its kinetic
    // energy held to 1e3 x that of the field drifting at U.
    const double ice_mass = broken_ice::ice_mass(p, p.field_length, p.field_width);
    probes::Guard guard(p.sample_every, {.reference_energy = 0.5 * ice_mass * p.drift_speed * p.drift_speed});
    probes::Frames frames(dir / "vtk", p.frame_every);
    const RunOutcome r = run_until(sim, p.t_end, guard, load_probe, progress, frames);
    loads.flush();
    out.wall_s = r.wall_s;
    out.guard = guard.record();
    if (out.samples > 0) {
      out.mean_fx = sum_fx / double(out.samples);
      out.mean_fz = sum_fz / double(out.samples);
    }
    return out;
  }
};

}  // namespace icedem::scenarios
