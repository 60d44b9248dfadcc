// SPDX-License-Identifier: MIT
// Packings of equal spheres for level ice and specimens, and their buoyant draft.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/math/vec3.hpp"
#include "icedem/water/water.hpp"

namespace icedem::scenarios {

/// A box-shaped packing: spheres of one radius in [0, length] x [0, width] x [0, thickness].
struct BoxPacking {
  double length = 1.0;     ///< along x, m
  double width = 1.0;      ///< along y, m
  double thickness = 0.2;  ///< along z, m
  double radius = 0.02;    ///< sphere radius, m
};

/// Hexagonal close packing (ABAB stacking, solid fraction pi / (3 sqrt 2) = 0.7405): in-plane
/// neighbours at 2r on a triangular lattice, layers 2r sqrt(2/3) apart. Every sphere touches
/// 12 neighbours inside the body, so bonds form an isotropic-in-plane lattice. Spheres lie
/// fully inside the box; the box is centred on the origin in x and y, its bottom at z = 0.
inline std::vector<math::Vec3<double>> hcp_packing(const BoxPacking& b) {
  const double r = b.radius;
  if (!(r > 0)) throw std::invalid_argument("packing radius must be in (0, inf) m, got " + std::to_string(r));
  if (b.length < 2 * r || b.width < 2 * r || b.thickness < 2 * r)
    throw std::invalid_argument("packing box " + std::to_string(b.length) + " x " + std::to_string(b.width) + " x " +
                                std::to_string(b.thickness) + " m is smaller than one sphere diameter " +
                                std::to_string(2 * r) + " m");
  const double dx = 2 * r, dy = std::sqrt(3.0) * r, dz = 2 * r * std::sqrt(2.0 / 3.0);
  const int nz = static_cast<int>(std::floor((b.thickness - 2 * r) / dz + 1e-9)) + 1;
  // A side of exactly n diameters holds n spheres whatever the rounding of the last centre:
  // an allowance relative to r (an absolute one drops a row once r is large or tiny).
  const double fit = 1e-9 * r;
  std::vector<math::Vec3<double>> out;
  for (int k = 0; k < nz; ++k) {
    // B layers sit over the centroids of A-layer triangles.
    const double ox = (k % 2) ? r : 0.0, oy = (k % 2) ? r / std::sqrt(3.0) : 0.0;
    for (int j = 0;; ++j) {
      const double y = r + oy + j * dy;
      if (y > b.width - r + fit) break;
      for (int i = 0;; ++i) {
        const double x = r + ox + ((j % 2) ? r : 0.0) + i * dx;
        if (x > b.length - r + fit) break;
        out.push_back({x - b.length / 2, y - b.width / 2, r + k * dz});
      }
    }
  }
  return out;
}

/// Layers of spheres through the thickness for an HCP sheet of thickness h and radius r.
inline int hcp_layers(double thickness, double radius) {
  return static_cast<int>(std::floor((thickness - 2 * radius) / (2 * radius * std::sqrt(2.0 / 3.0)) + 1e-9)) + 1;
}

/// Vertical shift that puts a rigid packing of equal spheres at its buoyant draft: the
/// submerged cap volumes add up to (rho_ice / rho_water) of the spheres' volume. Bisection on
/// the shift; the packing floats level because buoyancy and weight act on the same spheres.
inline double floating_shift(const std::vector<math::Vec3<double>>& x, double radius, double rho_ice, double rho_water,
                             double level) {
  if (!(rho_ice < rho_water))
    throw std::invalid_argument("ice density " + std::to_string(rho_ice) + " kg/m^3 must be below the water density " +
                                std::to_string(rho_water) + " kg/m^3 for the sheet to float");
  double zmin = x.at(0).z, zmax = x.at(0).z;
  for (const auto& p : x) {
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
  }
  const double target =
      rho_ice / rho_water * x.size() * (4.0 / 3.0) * 3.14159265358979323846 * radius * radius * radius;
  auto submerged = [&](double shift) {
    double v = 0;
    for (const auto& p : x) v += submerged_volume(p.z + shift, radius, level);
    return v;
  };
  double lo = level - zmax - radius, hi = level - zmin + radius;  // fully submerged .. dry
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (submerged(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace icedem::scenarios
