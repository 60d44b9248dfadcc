// SPDX-License-Identifier: MIT
// Where the ice is against the hull: the ship in level ice stepped as ship_level_ice builds it,
// printing at each sample the hull's load, how far the intact field lies from the hull and how
// fast that gap closes, whether the field moves as a whole, and the fragments the hull broke off
// (docs/ship-level/README.md: the unloaded travel after the first spike).
// usage: ship_level_ice_gap [--config=FILE] [key=value ...]   (the keys of ship_level_ice;
// t_end = 0 runs 0.5 s). Columns (CSV on stdout, one row per sample_every):
//   t, travel: s, m; resistance, Fz: the ice's force on the hull, N; broken: broken bonds;
//   gap, gap_id, gap_nx: the intact field's sphere nearest to the hull, its clearance (centre
//     to hull surface less its radius, m) and the x component of the hull's unit normal there;
//   travel_to_touch: gap / gap_nx, m: the travel after which the hull's plane there reaches that
//     sphere if the sphere stays where it is (the closing speed of a plane moving at v in x is
//     v n_x);
//   gap_x, gap_z: the nearest sphere's position, m;
//   overlaps, deepest: spheres that overlap the hull's surface (a load must come with every one)
//     and the smallest clearance of any sphere near the hull, m;
//   wall_rows: element-wall candidate rows; field_dx, field_vx: the free intact field's
//     mass-weighted mean x displacement (m) and x velocity (m/s);
//   band_fx: x force of the free ice on the held side bands through bonds and contacts, N;
//   fragments, fragment_spheres, fragment_mass, fragment_vx, fragment_vz, fragment_gap: the
//     pieces cut off the field by broken bonds (connected by intact bonds, no held sphere), kg,
//     m/s, and the smallest clearance of one to the hull, m.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <utility>
#include <vector>

#include "../bonded_ice_config.hpp"
#include "icedem/analysis/break_log.hpp"
#include "icedem/io/params.hpp"
#include "icedem/scenarios/ship_level_ice.hpp"

using namespace icedem;
using Scenario = scenarios::ShipLevelIce;
using V3 = math::Vec3<double>;

namespace {

/// Clearance of sphere (q, r) from the triangles (m) and the unit normal of the nearest one.
std::pair<double, V3> clearance(const V3& q, double r, const std::vector<Triangle<double>>& tris) {
  double best = std::numeric_limits<double>::infinity();
  V3 normal{};
  for (const auto& tr : tris) {
    const auto c = shapes::closest_point_on_triangle(q, tr.a, tr.b, tr.c);
    const double d2 = math::norm2(c.point - q);
    if (d2 < best) {
      best = d2;
      normal = math::cross(tr.b - tr.a, tr.c - tr.a);
    }
  }
  return {std::sqrt(best) - r, normal * (1.0 / std::sqrt(math::norm2(normal)))};
}

}  // namespace

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;
  const auto& p = *parsed;
  auto sim = Scenario::build<examples::BondedIce>(p);
  const double t_end = p.t_end > 0 ? p.t_end : 0.5;
  const Index n = sim.size();
  const auto start = sim.state();
  const double inner = p.field_width / 2 - Scenario::hold_band(p);
  std::vector<char> held(n);
  std::vector<double> mass(n);
  for (Index i = 0; i < n; ++i) {
    held[i] = p.edge_hold != 0 && std::abs(start.x[i].y) > inner;
    mass[i] = sim.mass(i);
  }
  const auto ends = sim.bond_ends();
  // Spheres farther than this ahead of the stem or beside the bow are not near the hull.
  const double reach_x = 0.3, reach_y = p.hull.form.beam / 2 + 0.1;
  std::printf(
      "t,travel,resistance,Fz,broken,gap,gap_id,gap_nx,travel_to_touch,gap_x,gap_z,overlaps,deepest,wall_rows,field_dx,"
      "field_vx,band_fx,fragments,fragment_spheres,fragment_mass,fragment_vx,fragment_vz,fragment_gap\n");
  double next = p.sample_every;
  while (sim.time() < t_end) {
    sim.step();
    if (double(sim.time()) + 1e-12 < next) continue;
    next += p.sample_every;
    const double travel = Scenario::travel(p, double(sim.time()));
    const double stem = -p.gap + travel;
    const auto load = sim.wall_load(0);
    const auto s = sim.state();
    const auto tris = sim.wall_triangles(0);
    const auto states = sim.bond_states();
    detail::DisjointSets comp(n);  // the intact-bond graph's components
    for (std::size_t b = 0; b < ends.size(); ++b)
      if (states[b].mode == bonds::BreakMode::intact) comp.join(ends[b].first, ends[b].second);
    // A component with a held sphere is the intact field (with rigid bands: both sides).
    std::vector<char> field(n, 0);
    for (Index i = 0; i < n; ++i)
      if (held[i]) field[comp.find(i)] = 1;
    const bool free_sides = p.edge_hold == 0;
    auto in_field = [&](Index i) { return free_sides || field[comp.find(i)]; };
    double gap = std::numeric_limits<double>::infinity(), nx = 0, fragment_gap = gap;
    Index gap_id = 0;
    int overlaps = 0;
    double deepest = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < n; ++i) {
      if (held[i] || s.x[i].x > stem + reach_x || std::abs(s.x[i].y) > reach_y) continue;
      const auto [g, normal] = clearance(s.x[i], s.radius[i], tris);
      overlaps += g < 0;
      deepest = std::min(deepest, g);
      if (!in_field(i)) {
        fragment_gap = std::min(fragment_gap, g);
      } else if (g < gap) {
        gap = g;
        gap_id = i;
        nx = normal.x;
      }
    }
    double field_m = 0, field_dx = 0, field_vx = 0, frag_m = 0, frag_vx = 0, frag_vz = 0;
    std::size_t frag_spheres = 0;
    std::vector<char> counted(n, 0);
    std::size_t fragments = 0;
    for (Index i = 0; i < n; ++i) {
      if (held[i]) continue;
      if (in_field(i)) {
        field_m += mass[i];
        field_dx += mass[i] * (s.x[i].x - start.x[i].x);
        field_vx += mass[i] * s.v[i].x;
      } else {
        const std::size_t r = comp.find(i);
        if (!counted[r]) fragments += (counted[r] = 1);
        ++frag_spheres;
        frag_m += mass[i];
        frag_vx += mass[i] * s.v[i].x;
        frag_vz += mass[i] * s.v[i].z;
      }
    }
    // The free ice's x force on the held bands: bonds and contacts with one held end. Both
    // lists give the force on their lower element.
    double band = 0;
    const auto bond_f = sim.bond_forces();
    for (std::size_t b = 0; b < ends.size(); ++b)
      if (held[ends[b].first] != held[ends[b].second]) band += held[ends[b].first] ? bond_f[b].x : -bond_f[b].x;
    const auto pairs = sim.contact_pairs();
    const auto contact_f = sim.contact_forces();
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (held[pairs[k].first] != held[pairs[k].second])
        band += held[pairs[k].first] ? contact_f[k].x : -contact_f[k].x;
    std::printf(
        "%.5f,%.5f,%.2f,%.2f,%zu,%.5f,%u,%.3f,%.4f,%.4f,%.4f,%d,%.2e,%zu,%.3g,%.3g,%.1f,%zu,%zu,%.3f,%.3f,%.3f,%.5f\n",
        double(sim.time()), travel, -double(load.force.x), double(load.force.z), sim.broken_bond_count(), gap,
        unsigned(gap_id), nx, nx > 0 ? gap / nx : -1.0, s.x[gap_id].x, s.x[gap_id].z, overlaps, deepest,
        sim.wall_row_count(), field_dx / field_m, field_vx / field_m, band, fragments, frag_spheres, frag_m,
        frag_m > 0 ? frag_vx / frag_m : 0.0, frag_m > 0 ? frag_vz / frag_m : 0.0,
        std::isfinite(fragment_gap) ? fragment_gap : -1.0);
    std::fflush(stdout);
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
