// SPDX-License-Identifier: MIT
// A level-ice sheet of bonded spheres that floats as a plate: packing, water cells, density, draft.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/core/types.hpp"
#include "icedem/scenarios/specimen.hpp"
#include "icedem/water/water.hpp"

namespace icedem::scenarios {

/// A sheet of thickness h over the rectangle [x0, x0 + L] x [y0, y0 + W], built from one of the
/// laboratory's packings (HCP, jittered HCP, random dense) and made to float as a plate:
/// - every element gets a water cell (water/water.hpp) with plan area a_k = L W V_k / sum(V) and
///   the column [bottom, bottom + h], so buoyancy, skin friction and added mass act per unit
///   area of sheet, exactly, whatever the packing;
/// - the elements' density is rho_i L W h / sum(V): the sheet weighs rho_i h per unit area (a
///   packing of solid fraction phi of spheres of density rho_i would weigh phi rho_i h) and
///   floats with its bottom face at level - (rho_i / rho_w) h;
/// - the column is the nominal thickness h, centred on the packing (an HCP packing of n layers
///   is 2r + (n - 1) 2r sqrt(2/3) thick, the largest that fits h): the laboratory measures E and
///   sigma_f of its beams on the same nominal section.
struct FloatingSheet {
  Specimen packing;                      ///< centres (m, at the draft) and radii (m)
  std::vector<WaterCell<double>> cells;  ///< per element
  double element_density = 0;            ///< kg/m^3
  double bottom = 0;                     ///< z of the sheet's bottom face at its draft, m
  double thickness = 0;                  ///< h, m
  double plan_area = 0;                  ///< L W, m^2
  double draft = 0;                      ///< (rho_i / rho_w) h, m
};

/// Builds the sheet (see FloatingSheet) with the free surface at `level`; D = 2 radius is the
/// (mean) sphere diameter, or the lattice spacing of the jittered lattice.
[[nodiscard]] inline FloatingSheet floating_sheet(double x0, double y0, double length, double width, double thickness,
                                                  double radius, const PackingParams& packing, double rho_ice,
                                                  double rho_water, double level = 0) {
  if (!(rho_ice > 0 && rho_ice < rho_water))
    throw std::invalid_argument("ice density " + std::to_string(rho_ice) + " kg/m^3 must be in (0, water density " +
                                std::to_string(rho_water) + ") kg/m^3 for the sheet to float");
  FloatingSheet s;
  s.packing = make_specimen({x0, y0, 0}, {length, width, thickness}, 2 * radius, packing);
  if (s.packing.size() == 0) throw std::invalid_argument("the sheet holds no spheres");
  const auto [lo, hi] = s.packing.extent();
  const double mid = 0.5 * (lo.z + hi.z);
  const double area = length * width;
  double volume = 0;
  for (double r : s.packing.radius) volume += detail::sphere_volume(r);
  s.thickness = thickness;
  s.plan_area = area;
  s.element_density = rho_ice * area * thickness / volume;
  s.draft = rho_ice / rho_water * thickness;
  s.bottom = level - s.draft;
  // Column bottom at mid - h/2 moves to s.bottom.
  const double shift = s.bottom - (mid - 0.5 * thickness);
  s.cells.resize(s.packing.size());
  for (std::size_t k = 0; k < s.packing.size(); ++k) {
    s.packing.x[k].z += shift;
    const double v = detail::sphere_volume(s.packing.radius[k]);
    s.cells[k] = {area * v / volume, s.packing.x[k].z - s.bottom, thickness};
  }
  s.packing.lo.z += shift;
  s.packing.hi.z += shift;
  return s;
}

/// Adds the sheet's elements to sim with `material` (whose density must be the sheet's
/// element_density) and their water cells; returns the id of the first (they are consecutive).
/// Velocity v0 (m/s) for every element.
template <class Sim>
Index add_floating_sheet(Sim& sim, const FloatingSheet& s, unsigned material, const math::Vec3<double>& v0 = {}) {
  using T = typename Sim::T;
  if (std::abs(sim.materials().at(material).density - s.element_density) > 1e-9 * s.element_density)
    throw std::invalid_argument(
        "add_floating_sheet: the material's density " + std::to_string(sim.materials()[material].density) +
        " kg/m^3 is not the sheet's element density " + std::to_string(s.element_density) + " kg/m^3");
  Index first = 0;
  for (std::size_t k = 0; k < s.packing.size(); ++k) {
    const auto& x = s.packing.x[k];
    const Index id =
        sim.add_element({T(x.x), T(x.y), T(x.z)}, T(s.packing.radius[k]), material, {T(v0.x), T(v0.y), T(v0.z)});
    sim.set_water_cell(id, {T(s.cells[k].area), T(s.cells[k].below), T(s.cells[k].height)});
    if (k == 0) first = id;
  }
  return first;
}

}  // namespace icedem::scenarios
