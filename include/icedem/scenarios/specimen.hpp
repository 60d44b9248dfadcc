// SPDX-License-Identifier: MIT
// Box specimens of bonded spheres for the virtual ice laboratory: HCP and random dense packings.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/analysis/fit.hpp"
#include "icedem/bonds/parallel_bond.hpp"
#include "icedem/contact/hertz_mindlin.hpp"
#include "icedem/contact/material.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/memory.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/params.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/scenarios/ice_sheet.hpp"

namespace icedem::scenarios {

/// How the spheres of a specimen are placed and bonded.
struct PackingParams {
  std::string packing =
      "hcp";  ///< "hcp" (equal spheres), "jittered" (HCP displaced at random) or "random" (dense, with a size spread)
  double jitter = 0.1;           ///< jittered: largest displacement / r; the spheres shrink to r (1 - jitter), -
  double size_spread = 0.2;      ///< random: radii uniform in [r (1 - s), r (1 + s)], r = D / 2, -
  double solid_fraction = 0.55;  ///< random: target sphere volume / box volume, -
  int seed = 1;                  ///< random: seed of the deterministic generator (std::mt19937_64)
  int max_sweeps = 4000;         ///< random: overlap-relaxation sweeps at the final size before giving up
  double bond_tolerance = 0.05;  ///< bond pairs whose gap is below this fraction of the smaller radius, -
  /// random: folder where generated packings are kept and found again (a large sheet takes
  /// minutes to pack; a packing read back is the one its parameters make, bit for bit); "" = none
  std::string cache;

  template <class V>
  void describe(V& v) {
    v("packing", packing, "", io::one_of({"hcp", "jittered", "random"}),
      "sphere packing: hcp, jittered (HCP displaced at random) or random (dense, size spread)");
    v("jitter", jitter, "-", io::at_least(0.0).upto(0.15), "jittered: largest displacement / lattice radius");
    v("size_spread", size_spread, "-", io::at_least(0.0).below(0.5),
      "random: relative half-width of the radius spread");
    v("solid_fraction", solid_fraction, "-", io::above(0.2).upto(0.62), "random: target solid fraction in the box");
    v("seed", seed, "-", io::range(0, 2147483647), "random: generator seed");
    v("max_sweeps", max_sweeps, "-", io::range(10, 1000000), "random: relaxation sweeps at full size");
    v("bond_tolerance", bond_tolerance, "-", io::at_least(0.0).below(1.0), "bond gap tolerance / smaller radius");
    v("cache", cache, "", "random: folder that keeps generated packings (empty: none)");
  }
};

/// Micro-parameters of the bonded ice: bonds (Potyondy & Cundall 2004) and the contact law
/// that takes over when a bond has broken.
struct BondedIceParams {
  double density = 910.0;          ///< ice density, kg/m^3 (REFERENCE.md: 900-920)
  double bond_modulus = 1e9;       ///< parallel-bond modulus E_b, Pa
  double stiffness_ratio = 2.5;    ///< bond kn / ks, -
  double radius_multiplier = 1.0;  ///< bond radius / smaller sphere radius (lambda), -
  double tensile_strength = 1e6;   ///< bond tensile strength, Pa
  double shear_strength = 1e6;     ///< bond shear strength, Pa
  double contact_modulus = 0.0;    ///< Hertz modulus of broken-bond contacts, Pa; 0 = bond_modulus
  double friction = 0.2;           ///< ice-ice friction (REFERENCE.md: 0.05-0.3), -
  double restitution = 0.3;        ///< ice-ice restitution, -

  template <class V>
  void describe(V& v) {
    v("density", density, "kg/m^3", io::above(0.0), "ice density");
    v("bond_modulus", bond_modulus, "Pa", io::above(0.0), "parallel-bond modulus E_b");
    v("stiffness_ratio", stiffness_ratio, "-", io::above(0.0), "bond normal/shear stiffness ratio");
    v("radius_multiplier", radius_multiplier, "-", io::above(0.0).upto(1.0), "bond radius / sphere radius");
    v("tensile_strength", tensile_strength, "Pa", io::above(0.0), "bond tensile strength");
    v("shear_strength", shear_strength, "Pa", io::above(0.0), "bond shear strength");
    v("contact_modulus", contact_modulus, "Pa", io::at_least(0.0), "contact modulus (0 = bond_modulus)");
    v("friction", friction, "-", io::at_least(0.0), "ice-ice friction coefficient");
    v("restitution", restitution, "-", io::above(0.0).upto(1.0), "ice-ice restitution");
  }

  /// The contact material of the ice elements.
  [[nodiscard]] contact::Material material() const {
    contact::Material m = contact::sea_ice();
    m.density = density;
    m.youngs_modulus = contact_modulus > 0 ? contact_modulus : bond_modulus;
    m.friction = friction;
    m.restitution = restitution;
    return m;
  }
};

/// Spheres of a specimen, with how they were made.
struct Specimen {
  std::vector<math::Vec3<double>> x;  ///< centres, m
  std::vector<double> radius;         ///< radii, m
  math::Vec3<double> lo, hi;          ///< the nominal box, m
  double solid_fraction = 0;          ///< sphere volume / nominal box volume, -
  std::string method;                 ///< how the packing was made, one line
  int sweeps = 0;                     ///< random: relaxation sweeps used
  double max_overlap = 0;             ///< random: largest remaining overlap / smaller radius, -
  double bond_gap = 0;                ///< extra gap / smaller radius that bonding must bridge (jittered lattice), -

  [[nodiscard]] std::size_t size() const { return x.size(); }
  /// Extent of the spheres themselves (centres +- radius), m.
  [[nodiscard]] std::pair<math::Vec3<double>, math::Vec3<double>> extent() const {
    math::Vec3<double> a = x.at(0), b = x.at(0);
    for (std::size_t k = 0; k < x.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        a[c] = std::min(a[c], x[k][c] - radius[k]);
        b[c] = std::max(b[c], x[k][c] + radius[k]);
      }
    return {a, b};
  }
};

namespace detail {

/// Uniform double in [0, 1) from the top 53 bits of mt19937_64 (whose sequence the C++
/// standard fixes), so a seed gives the same packing with every compiler and library.
inline double uniform01(std::mt19937_64& g) { return double(g() >> 11) * (1.0 / 9007199254740992.0); }

inline double sphere_volume(double r) { return 4.0 / 3.0 * math::pi<double> * r * r * r; }

inline void check_box(const math::Vec3<double>& size, double diameter) {
  for (int c = 0; c < 3; ++c)
    if (!(size[c] >= diameter))
      throw std::invalid_argument("specimen side " + std::to_string(size[c]) + " m is below the sphere diameter " +
                                  std::to_string(diameter) + " m; allowed range [D, inf)");
}

/// One sweep of overlap relaxation (Gauss-Seidel, fixed order): every overlapping pair is
/// pushed apart along its line of centres by the whole overlap, half to each sphere, and
/// every sphere is kept inside the box. Returns the largest overlap / smaller radius seen.
inline double relax_sweep(std::vector<math::Vec3<double>>& x, const std::vector<double>& r, double scale,
                          const math::Vec3<double>& lo, const math::Vec3<double>& hi) {
  const std::size_t n = x.size();
  const double rmax = scale * *std::max_element(r.begin(), r.end());
  const double cell = 2 * rmax;
  int dims[3];
  for (int c = 0; c < 3; ++c) dims[c] = std::max(1, int(std::floor((hi[c] - lo[c]) / cell)));
  auto coord = [&](double v, int c) {
    const int k = int(std::floor((v - lo[c]) / (hi[c] - lo[c]) * dims[c]));
    return std::clamp(k, 0, dims[c] - 1);
  };
  const std::size_t ncell = std::size_t(dims[0]) * dims[1] * dims[2];
  std::vector<std::uint32_t> count(ncell + 1, 0), order(n);
  std::vector<std::uint32_t> cell_of(n);
  for (std::size_t k = 0; k < n; ++k) {
    cell_of[k] =
        std::uint32_t((std::size_t(coord(x[k].z, 2)) * dims[1] + coord(x[k].y, 1)) * dims[0] + coord(x[k].x, 0));
    ++count[cell_of[k] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
  {
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order[fill[cell_of[k]]++] = std::uint32_t(k);
  }
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = scale * r[i];
    const int cx = coord(x[i].x, 0), cy = coord(x[i].y, 1), cz = coord(x[i].z, 2);
    for (int iz = std::max(cz - 1, 0); iz <= std::min(cz + 1, dims[2] - 1); ++iz)
      for (int iy = std::max(cy - 1, 0); iy <= std::min(cy + 1, dims[1] - 1); ++iy)
        for (int ix = std::max(cx - 1, 0); ix <= std::min(cx + 1, dims[0] - 1); ++ix) {
          const std::size_t c = (std::size_t(iz) * dims[1] + iy) * dims[0] + ix;
          for (std::uint32_t s = count[c]; s < count[c + 1]; ++s) {
            const std::uint32_t j = order[s];
            if (j <= i) continue;
            const double rj = scale * r[j];
            const math::Vec3<double> d = x[j] - x[i];
            const double dist = math::norm(d);
            const double overlap = ri + rj - dist;
            if (overlap <= 0) continue;
            worst = std::max(worst, overlap / std::min(ri, rj));
            // Coincident centres (probability zero) are split along x.
            const math::Vec3<double> u = dist > 0 ? d / dist : math::Vec3<double>{1, 0, 0};
            x[i] -= u * (0.5 * overlap);
            x[j] += u * (0.5 * overlap);
          }
        }
    for (int c = 0; c < 3; ++c) x[i][c] = std::clamp(x[i][c], lo[c] + ri, hi[c] - ri);
  }
  // Spheres moved by later pairs may have left the box: clamp everything once more.
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) x[k][c] = std::clamp(x[k][c], lo[c] + scale * r[k], hi[c] - scale * r[k]);
  return worst;
}

}  // namespace detail

/// Hexagonal close packing of spheres of diameter D (hcp_packing: ABAB layers stacked along
/// z, solid fraction 0.7405 in the bulk), centred in the box [lo, lo + size] in x and y and
/// resting on its bottom face z = lo.z. Spheres lie fully inside the box.
[[nodiscard]] inline Specimen hcp_specimen(const math::Vec3<double>& lo, const math::Vec3<double>& size,
                                           double diameter) {
  detail::check_box(size, diameter);
  const double r = diameter / 2;
  // A relative allowance of 1e-9 on the box as well: D = (D/L) L is rounded, and a side of
  // exactly n diameters must hold n spheres (hcp_packing allows 1e-9 r on each centre).
  const double fit = 1 + 1e-9;
  auto x = hcp_packing({size.x * fit, size.y * fit, size.z * fit, r});
  Specimen s;
  s.lo = lo;
  s.hi = lo + size;
  s.radius.assign(x.size(), r);
  s.x = std::move(x);
  // hcp_packing fills from the corner (-L/2, -W/2, 0): centre the packing in x and y.
  auto [a, b] = s.extent();
  const math::Vec3<double> shift{lo.x + size.x / 2 - (a.x + b.x) / 2, lo.y + size.y / 2 - (a.y + b.y) / 2, lo.z - a.z};
  for (auto& p : s.x) p += shift;
  s.solid_fraction = double(s.size()) * detail::sphere_volume(r) / (size.x * size.y * size.z);
  s.method = "hexagonal close packing (ABAB along z), equal spheres";
  return s;
}

/// Random dense packing with a size spread, by collective rearrangement (overlap relaxation,
/// in the spirit of Clarke & Wiley 1987, Phys. Rev. B 35, 7350): N radii uniform in
/// [r (1 - s), r (1 + s)] with N chosen for the target solid fraction; centres uniform in the
/// box; then the radii grow from half size to full size in 40 stages, each followed by
/// Gauss-Seidel sweeps that push overlapping pairs apart and keep spheres in the box, and
/// at full size sweeps go on until the largest overlap is below 1e-4 of the smaller radius.
/// If that fails within max_sweeps, all radii shrink by 0.5 % and the sweeps resume (the
/// achieved solid fraction is then below the target; it is reported). Deterministic for a
/// seed (mt19937_64 and a fixed sweep order).
[[nodiscard]] inline Specimen random_specimen(const math::Vec3<double>& lo, const math::Vec3<double>& size,
                                              double diameter, const PackingParams& p) {
  detail::check_box(size, diameter * (1 + p.size_spread));
  if (!(p.size_spread >= 0 && p.size_spread < 0.5))
    throw std::invalid_argument("size_spread = " + std::to_string(p.size_spread) + " is outside [0, 0.5)");
  const double r0 = diameter / 2, s = p.size_spread;
  const double volume = size.x * size.y * size.z;
  // Mean of r^3 for r uniform in r0 [1 - s, 1 + s]: r0^3 (1 + s^2).
  const auto n =
      static_cast<std::size_t>(std::llround(p.solid_fraction * volume / (detail::sphere_volume(r0) * (1 + s * s))));
  if (n < 2) throw std::invalid_argument("random packing: fewer than 2 spheres fit the box");
  std::mt19937_64 gen(static_cast<std::uint64_t>(p.seed));
  Specimen out;
  out.lo = lo;
  out.hi = lo + size;
  out.radius.resize(n);
  out.x.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.radius[k] = r0 * (1 + s * (2 * detail::uniform01(gen) - 1));
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) {
      const double rk = out.radius[k];
      out.x[k][c] = lo[c] + rk + (size[c] - 2 * rk) * detail::uniform01(gen);
    }
  const double tol = 1e-4;
  const int stages = 40;
  for (int st = 1; st <= stages; ++st) {
    const double scale = 0.5 + 0.5 * double(st) / stages;
    for (int k = 0; k < 10; ++k)
      if (detail::relax_sweep(out.x, out.radius, scale, out.lo, out.hi) < tol) break;
  }
  int sweeps = 0, since_shrink = 0;
  double worst = 1;
  while (true) {
    worst = detail::relax_sweep(out.x, out.radius, 1.0, out.lo, out.hi);
    ++sweeps;
    ++since_shrink;
    if (worst < tol) break;
    if (since_shrink >= p.max_sweeps) {
      for (auto& r : out.radius) r *= 0.995;
      since_shrink = 0;
      if (sweeps > 50 * p.max_sweeps)
        throw std::runtime_error("random packing did not converge; lower solid_fraction (now " +
                                 std::to_string(p.solid_fraction) + ")");
    }
  }
  double vs = 0;
  for (double r : out.radius) vs += detail::sphere_volume(r);
  out.solid_fraction = vs / volume;
  out.sweeps = sweeps;
  out.max_overlap = worst;
  out.method = "random dense packing by overlap relaxation (collective rearrangement), radii uniform in D/2 (1 +- " +
               std::to_string(s) + ")";
  return out;
}

/// HCP lattice of spacing D with every sphere displaced by a random vector, uniform in the ball of
/// radius jitter D/2, and shrunk to the radius (1 - jitter) D/2 so that no two overlap (a
/// bonded pair that overlapped would spring apart when its bond breaks). The bond network keeps
/// the lattice's neighbours, but its bond lengths and directions vary by up to about 2 jitter,
/// so no row of bonds is a straight plane of equal bonds for a crack to run along. Deterministic
/// for a seed (mt19937_64, rejection sampling in the unit cube).
[[nodiscard]] inline Specimen jittered_specimen(const math::Vec3<double>& lo, const math::Vec3<double>& size,
                                                double diameter, const PackingParams& p) {
  if (!(p.jitter >= 0 && p.jitter <= 0.15))
    throw std::invalid_argument("jitter = " + std::to_string(p.jitter) + " is outside [0, 0.15]");
  Specimen s = hcp_specimen(lo, size, diameter);
  const double r = diameter / 2, amp = p.jitter * r;
  std::mt19937_64 gen(static_cast<std::uint64_t>(p.seed));
  for (auto& x : s.x) {
    math::Vec3<double> d;
    do {
      d = {2 * detail::uniform01(gen) - 1, 2 * detail::uniform01(gen) - 1, 2 * detail::uniform01(gen) - 1};
    } while (math::norm2(d) > 1);
    x += d * amp;
  }
  for (auto& ri : s.radius) ri = r * (1 - p.jitter);
  // Lattice neighbours lie 2r apart; displaced, their gap is at most 2r (1 + jitter) - 2r (1 - jitter).
  s.bond_gap = 4 * p.jitter / (1 - p.jitter);
  s.solid_fraction *= std::pow(1 - p.jitter, 3);
  s.method = "hexagonal close packing of spacing D, each sphere displaced at random by up to " +
             std::to_string(p.jitter) + " D/2 and shrunk to diameter D (1 - " + std::to_string(p.jitter) + ")";
  return s;
}

namespace detail {

/// File of a cached random packing: FNV-1a over everything random_specimen reads.
inline std::filesystem::path packing_cache_file(const math::Vec3<double>& lo, const math::Vec3<double>& size,
                                                double diameter, const PackingParams& p) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  };
  const std::uint32_t version = 1;
  mix(&version, sizeof version);
  for (int c = 0; c < 3; ++c) {
    mix(&lo[c], sizeof(double));
    mix(&size[c], sizeof(double));
  }
  mix(&diameter, sizeof diameter);
  mix(&p.size_spread, sizeof p.size_spread);
  mix(&p.solid_fraction, sizeof p.solid_fraction);
  mix(&p.seed, sizeof p.seed);
  mix(&p.max_sweeps, sizeof p.max_sweeps);
  char name[40];
  std::snprintf(name, sizeof name, "packing-%016llx.bin", static_cast<unsigned long long>(h));
  return std::filesystem::path(p.cache) / name;
}

/// The cached packing, if the file holds one; nothing for a missing or unreadable file.
inline std::optional<Specimen> read_cached_packing(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  char magic[8] = {};
  std::uint64_t n = 0;
  Specimen s;
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || std::string(magic, 8) != std::string("icedemP1", 8) || n > (1ull << 32)) return std::nullopt;
  s.x.resize(n);
  s.radius.resize(n);
  in.read(reinterpret_cast<char*>(s.x.data()), std::streamsize(n * sizeof(math::Vec3<double>)));
  in.read(reinterpret_cast<char*>(s.radius.data()), std::streamsize(n * sizeof(double)));
  double meta[3];
  in.read(reinterpret_cast<char*>(meta), sizeof meta);
  in.read(reinterpret_cast<char*>(&s.sweeps), sizeof s.sweeps);
  if (!in) return std::nullopt;
  s.solid_fraction = meta[0];
  s.max_overlap = meta[1];
  s.bond_gap = meta[2];
  return s;
}

/// Writes the packing beside its cache file and renames it over: a reader never sees half a file.
inline void write_cached_packing(const std::filesystem::path& file, const Specimen& s) {
  io::write_file_atomically(file, [&](std::ostream& out) {
    const std::uint64_t n = s.size();
    const double meta[3] = {s.solid_fraction, s.max_overlap, s.bond_gap};
    out.write("icedemP1", 8);
    out.write(reinterpret_cast<const char*>(&n), sizeof n);
    out.write(reinterpret_cast<const char*>(s.x.data()), std::streamsize(n * sizeof(math::Vec3<double>)));
    out.write(reinterpret_cast<const char*>(s.radius.data()), std::streamsize(n * sizeof(double)));
    out.write(reinterpret_cast<const char*>(meta), sizeof meta);
    out.write(reinterpret_cast<const char*>(&s.sweeps), sizeof s.sweeps);
  });
}

}  // namespace detail

/// The specimen of packing p in the box [lo, lo + size] for spheres of (mean) diameter D (for
/// the jittered lattice: its spacing). A random packing is read from p.cache when it is there.
[[nodiscard]] inline Specimen make_specimen(const math::Vec3<double>& lo, const math::Vec3<double>& size,
                                            double diameter, const PackingParams& p) {
  if (p.packing == "hcp") return hcp_specimen(lo, size, diameter);
  if (p.packing == "jittered") return jittered_specimen(lo, size, diameter, p);
  if (p.packing == "random") {
    if (p.cache.empty()) return random_specimen(lo, size, diameter, p);
    const auto file = detail::packing_cache_file(lo, size, diameter, p);
    if (auto cached = detail::read_cached_packing(file)) {
      cached->lo = lo;
      cached->hi = lo + size;
      cached->method = "random dense packing read from " + file.string();
      return *cached;
    }
    Specimen s = random_specimen(lo, size, diameter, p);
    detail::write_cached_packing(file, s);
    return s;
  }
  throw std::invalid_argument("packing = " + p.packing + " is not one of {hcp, jittered, random}");
}

/// Number of spheres make_specimen would place, without placing them (random packings: the
/// count follows from the target solid fraction alone), for budgets such as max_particles.
[[nodiscard]] inline std::size_t predicted_size(const math::Vec3<double>& size, double diameter,
                                                const PackingParams& p) {
  if (p.packing == "hcp" || p.packing == "jittered") return hcp_specimen({}, size, diameter).size();
  const double r0 = diameter / 2, s = p.size_spread;
  return static_cast<std::size_t>(
      std::llround(p.solid_fraction * size.x * size.y * size.z / (detail::sphere_volume(r0) * (1 + s * s))));
}

/// Bonds and contact-pair capacity per sphere of a bonded packing, for the memory estimate: an
/// HCP sphere has 12 touching neighbours (6 bonds each), the random sheet packing of the cone's
/// default case 4.7 (2841 spheres, 13 294 bonds, tolerance 0.7 r). The contact list holds the
/// unbonded candidates within the skin, which grow as bonds break into contacts: counted as many.
inline constexpr double bonds_per_sphere = 6.0;
inline constexpr double pairs_per_sphere = 6.0;

/// Refuses (io::ParameterError: the model's size, the memory the machine has, `advice`) a
/// bonded packing of about n spheres whose model would not fit the host's available memory or,
/// in a CUDA build, the GPU's free memory (engine/memory.hpp; the Config of the programs:
/// double, parallel bonds, Hertz-Mindlin; host backends keep the columns in host memory).
inline void check_bonded_memory(double n, const std::string& what, const std::string& advice,
                                std::optional<double> host = available_host_bytes(),
                                std::optional<double> device = available_device_bytes()) {
  const auto e = estimate_memory<double, bonds::ParallelBond<double>::State, contact::HertzMindlin<double>::History>(
      {.elements = n, .bonds = bonds_per_sphere * n, .pairs = pairs_per_sphere * n}, columns_in_host_memory);
  require_memory<io::ParameterError>(e, what, advice, host, device);
}

/// Refuses, before a sphere is placed, a specimen of packing p in a box of `size` (m) for
/// spheres of diameter D (m) whose model would not fit the memory (check_bonded_memory), naming
/// the box, the diameter and the count: HCP and the jittered lattice at their densest,
/// pi / (3 sqrt 2) of the box, random packings at their target solid fraction.
inline void check_specimen_memory(const math::Vec3<double>& size, double diameter, const PackingParams& p,
                                  std::optional<double> host = available_host_bytes(),
                                  std::optional<double> device = available_device_bytes()) {
  const bool random = p.packing == "random";
  const double phi = random ? p.solid_fraction : math::pi<double> / (3 * std::sqrt(2.0));
  const double s = random ? p.size_spread : 0.0;
  const double n = phi * size.x * size.y * size.z / (detail::sphere_volume(diameter / 2) * (1 + s * s));
  char what[200];
  std::snprintf(what, sizeof what,
                "a %s specimen of %.6g m x %.6g m x %.6g m holds about %.3g spheres of diameter %.6g m",
                p.packing.c_str(), size.x, size.y, size.z, n, diameter);
  check_bonded_memory(n, what,
                      "make the specimen smaller or the spheres larger (diameter): the count goes as its volume / "
                      "diameter^3",
                      host, device);
}

/// The velocity field "at rest": every sphere starts still.
struct AtRest {
  math::Vec3<double> operator()(const math::Vec3<double>&) const { return {}; }
};

/// Adds the specimen's spheres to sim with material `material` and initial velocity
/// velocity_of(x) (m/s; a test starts with the quasi-static velocity field of its loading, so
/// that the sudden start of the platens sends no stress wave through the specimen), sets the
/// bond law from ice and bonds every pair whose gap is below bond_tolerance (plus the gap the
/// packing itself leaves, Specimen::bond_gap) of the smaller radius (all elements of sim: add walls, not other
/// elements, after this). Returns the id of the first element (they are consecutive) and the number of bonds.
template <class Sim, class VelocityField = AtRest>
std::pair<Index, std::size_t> add_specimen(Sim& sim, const Specimen& s, unsigned material, const BondedIceParams& ice,
                                           double bond_tolerance, const VelocityField& velocity_of = {}) {
  using T = typename Sim::T;
  Index first = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const math::Vec3<double> v = velocity_of(s.x[k]);
    const Index id =
        sim.add_element({T(s.x[k].x), T(s.x[k].y), T(s.x[k].z)}, T(s.radius[k]), material, {T(v.x), T(v.y), T(v.z)});
    if (k == 0) first = id;
  }
  sim.set_bond_params({.modulus = T(ice.bond_modulus),
                       .stiffness_ratio = T(ice.stiffness_ratio),
                       .radius_multiplier = T(ice.radius_multiplier),
                       .tensile_strength = T(ice.tensile_strength),
                       .shear_strength = T(ice.shear_strength)});
  const std::size_t bonds = sim.bond_neighbours(bond_tolerance + s.bond_gap);
  return {first, bonds};
}

/// The same test rerun at half the loading rate: a quasi-static result does not change.
struct RateCheck {
  bool done = false;           ///< false when the check was not asked for
  double strength = 0;         ///< sigma at half the rate, Pa
  double modulus = 0;          ///< E at half the rate, Pa
  double strength_change = 0;  ///< relative change of the strength, -
  double modulus_change = 0;   ///< relative change of E, -
};

/// Runs a specimen test again with the parameters q (the caller has halved the loading rate),
/// writing no files, and compares its strength and modulus with those of the first run r.
template <class Scenario, class Config, class Params, class Result, class Strength>
RateCheck rerun_at_half_rate(Params q, const Result& r, Strength strength, std::ostream& log) {
  q.write_files = false;
  q.rate_check = false;
  log << "quasi-static check: rerun at half the loading rate\n";
  auto sim = Scenario::template build<Config>(q);
  const Result h = Scenario::run(sim, q, log);
  return {true, strength(h), h.youngs_modulus, strength(h) / strength(r) - 1, h.youngs_modulus / r.youngs_modulus - 1};
}

/// Straight line through the rising part of a load curve: the points before the peak of y
/// whose y lies in [low, high] x peak (e.g. 10 %-40 % of the peak stress).
struct ElasticFit {
  double slope = 0;        ///< dy/dx, unit of y per unit of x
  double intercept = 0;    ///< unit of y
  double r2 = 0;           ///< coefficient of determination, -
  std::size_t points = 0;  ///< points in the window
  double peak = 0;         ///< largest y, unit of y
  std::size_t peak_index = 0;
};

/// Fits y(x) over the pre-peak window [low, high] x max(y). Throws std::runtime_error when
/// fewer than 3 points fall into the window (sample more often, or load more slowly).
[[nodiscard]] inline ElasticFit fit_rising_part(const std::vector<double>& x, const std::vector<double>& y, double low,
                                                double high) {
  ElasticFit f;
  for (std::size_t k = 0; k < y.size(); ++k)
    if (y[k] > f.peak) {
      f.peak = y[k];
      f.peak_index = k;
    }
  std::vector<double> wx, wy;
  for (std::size_t k = 0; k < f.peak_index; ++k)
    if (y[k] >= low * f.peak && y[k] <= high * f.peak) {
      wx.push_back(x[k]);
      wy.push_back(y[k]);
    }
  f.points = wx.size();
  if (f.points < 3)
    throw std::runtime_error("elastic fit: only " + std::to_string(f.points) + " samples between " +
                             std::to_string(low) + " and " + std::to_string(high) +
                             " of the peak; sample more often or load more slowly");
  const auto lf = analysis::linear_fit(wx, wy);
  f.slope = lf.slope;
  f.intercept = lf.intercept;
  f.r2 = lf.r2;
  return f;
}

}  // namespace icedem::scenarios
