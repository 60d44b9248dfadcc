// SPDX-License-Identifier: MIT
// The model as built on the host before a run: materials, elements with their flags and water
// cells, bond parameters and bonds, walls. A Simulation is built through it and uploads it at
// initialize(); after that it is read only (and fingerprinted by engine/checkpoint.hpp).
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/contact/material.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/reductions.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/geometry/mesh.hpp"
#include "icedem/neighbor/cell_grid.hpp"
#include "icedem/water/water.hpp"

namespace icedem {

/// Host-side building of a simulation of scalar T and bond law BondLaw (its base class).
template <class T, class BondLaw>
class Model {
 public:
  using V3 = math::Vec3<T>;
  using BondParams = typename BondLaw::Params;

  /// Adds a material; returns its id.
  unsigned add_material(const contact::Material& m) {
    require_building("add_material");
    contact::validate(m);
    materials_.push_back(m);
    return static_cast<unsigned>(materials_.size() - 1);
  }
  /// Overrides the friction and restitution of a material pair (both orders).
  void set_pair(unsigned a, unsigned b, double friction, double restitution) {
    require_building("set_pair");
    overrides_.push_back({static_cast<int>(a), static_cast<int>(b), friction, restitution});
  }

  /// Adds a sphere of radius r (m) at x (m) with velocity v (m/s) and spin w (rad/s).
  Index add_element(const V3& x, T r, unsigned material, const V3& v = {}, const V3& w = {}) {
    require_building("add_element");
    if (!(r > T(0))) throw std::invalid_argument("element radius must be in (0, inf) m, got " + std::to_string(r));
    if (material >= materials_.size())
      throw std::invalid_argument("element material id " + std::to_string(material) + " is not defined");
    h_x_.push_back(x);
    h_v_.push_back(v);
    h_w_.push_back(w);
    h_r_.push_back(r);
    h_mat_.push_back(material);
    h_flags_.push_back(0);
    h_fext_.push_back({});
    return static_cast<Index>(h_x_.size() - 1);
  }
  /// Prescribes the element's velocity (translation) and/or spin for the whole run; with
  /// `free_heave` a prescribed translation holds only the horizontal velocity and the element
  /// moves vertically under its forces (a drive that pushes floating ice without holding it).
  void prescribe(Index i, bool translation, bool rotation, bool free_heave = false) {
    require_building("prescribe");
    h_flags_.at(i) = static_cast<unsigned char>((translation ? detail::fixed_translation : 0) |
                                                (rotation ? detail::fixed_rotation : 0) |
                                                (translation && free_heave ? detail::free_heave : 0));
  }
  /// Makes element i part of a rigidly driven reservoir (a sheet's ice not yet fed into the
  /// domain): it moves at the prescribed velocity and costs no force evaluation, nor do the
  /// bonds between two such elements, until release() frees it.
  void make_dormant(Index i) {
    require_building("make_dormant");
    h_flags_.at(i) = detail::fixed_translation | detail::fixed_rotation | detail::dormant;
  }

  /// Makes free element i part of the viscous boundary (Settings::boundary): a dashpot pulls
  /// it horizontally toward the far field's velocity, standing for the ice beyond the domain.
  void add_to_viscous_boundary(Index i) {
    require_building("add_to_viscous_boundary");
    if (h_flags_.at(i) != 0)
      throw std::invalid_argument("add_to_viscous_boundary: element " + std::to_string(i) +
                                  " is prescribed or dormant; only a free element can be part of the boundary");
    h_flags_[i] = detail::viscous_boundary;
  }

  /// Makes element i a cell of a floating sheet for the water law (water/water.hpp: buoyancy by
  /// plan area over its column, skin friction, form drag where exposed, heave added mass);
  /// without one an element floats as a free sphere.
  void set_water_cell(Index i, const WaterCell<T>& cell) {
    require_building("set_water_cell");
    if (!(cell.area > T(0)) || !(cell.height > T(0)) || !(cell.below >= T(0) && cell.below <= cell.height))
      throw std::invalid_argument("water cell of element " + std::to_string(i) +
                                  ": area = " + std::to_string(cell.area) +
                                  " m^2 must be in (0, inf), height = " + std::to_string(cell.height) +
                                  " m in (0, inf) and below = " + std::to_string(cell.below) + " m in [0, height]");
    if (h_cell_.size() < h_x_.size()) h_cell_.resize(h_x_.size());
    h_cell_.at(i) = cell;
  }

  /// Sets the bond law parameters (before bonds are created).
  void set_bond_params(const BondParams& p) {
    require_building("set_bond_params");
    if constexpr (requires { p.damping_normal; }) {
      const std::pair<const char*, T> ratios[] = {{"damping_normal", p.damping_normal},
                                                  {"damping_shear", p.damping_shear},
                                                  {"damping_twist", p.damping_twist},
                                                  {"damping_bending", p.damping_bending}};
      for (const auto& [key, v] : ratios)
        if (!(v >= T(0) && v < T(1)))
          throw std::invalid_argument("bond " + std::string(key) + " = " + std::to_string(v) +
                                      " is outside the allowed range [0, 1) (a critical damping ratio)");
    }
    bond_params_ = p;
  }
  /// Bonds i and j at their current distance.
  void add_bond(Index i, Index j) {
    require_building("add_bond");
    static_assert(BondLaw::enabled, "the bond law of this policy bundle is NoBond");
    if (i == j || i >= h_x_.size() || j >= h_x_.size()) throw std::invalid_argument("add_bond: invalid element ids");
    if (i > j) std::swap(i, j);
    h_bonds_.push_back({i, j});
  }
  /// Bonds every pair whose gap ri + rj - d is above -tolerance * min(ri, rj); returns the
  /// number of new bonds.
  std::size_t bond_neighbours(double tolerance) {
    require_building("bond_neighbours");
    if (!(tolerance >= 0 && tolerance < 1))
      throw std::invalid_argument("bond tolerance must be in [0, 1) of the smaller radius, got " +
                                  std::to_string(tolerance));
    const std::size_t before = h_bonds_.size();
    if (h_x_.empty()) return 0;
    // Host cell grid (one-off); the same grid code as the step's broad phase.
    T rmax = *std::max_element(h_r_.begin(), h_r_.end());
    detail::Box<T> box{h_x_[0], h_x_[0]};
    for (const auto& p : h_x_) box = detail::MinMax<T>{}(box, {p, p});
    const T cell = T(2) * rmax * T(1 + tolerance);
    const auto grid = neighbor::CellGrid<T>::make(box.lo, box.hi, cell, std::max<std::size_t>(8 * h_x_.size(), 64));
    std::vector<std::pair<CellId, Index>> keyed(h_x_.size());
    for (Index k = 0; k < h_x_.size(); ++k) keyed[k] = {grid.id(h_x_[k]), k};
    std::sort(keyed.begin(), keyed.end());
    std::vector<Index> begin(grid.cells() + 1, 0);
    for (const auto& kv : keyed) ++begin[kv.first + 1];
    for (std::size_t c = 0; c < grid.cells(); ++c) begin[c + 1] += begin[c];
    for (Index i = 0; i < h_x_.size(); ++i) {
      int cx, cy, cz;
      grid.coords(h_x_[i], cx, cy, cz);
      for (int iz = std::max(cz - 1, 0); iz <= std::min(cz + 1, grid.nz - 1); ++iz)
        for (int iy = std::max(cy - 1, 0); iy <= std::min(cy + 1, grid.ny - 1); ++iy)
          for (int ix = std::max(cx - 1, 0); ix <= std::min(cx + 1, grid.nx - 1); ++ix) {
            const CellId c = grid.id(ix, iy, iz);
            for (Index s = begin[c]; s < begin[c + 1]; ++s) {
              const Index j = keyed[s].second;
              if (j <= i) continue;
              const T gap = math::norm(h_x_[j] - h_x_[i]) - h_r_[i] - h_r_[j];
              if (gap < T(tolerance) * std::min(h_r_[i], h_r_[j])) add_bond(i, j);
            }
          }
    }
    return h_bonds_.size() - before;
  }

  /// Adds a rigid wall from a triangle mesh with prescribed motion; returns its id.
  unsigned add_wall(const geometry::TriangleMesh& mesh, unsigned material, const WallMotion<T>& motion = {}) {
    require_building("add_wall");
    if (mesh.triangles.empty()) throw std::invalid_argument("wall '" + mesh.name + "' has no triangles");
    if (material >= materials_.size()) throw std::invalid_argument("wall material id is not defined");
    WallHost w;
    w.name = mesh.name;
    w.material = material;
    w.motion = motion;
    w.first = static_cast<unsigned>(h_tri_.size());
    T reach = 0;
    for (const auto& tri : mesh.triangles) {
      Triangle<T> t;
      for (int c = 0; c < 3; ++c) {
        const auto& p = mesh.vertices.at(tri[c]);
        (c == 0 ? t.a : c == 1 ? t.b : t.c) = V3{T(p.x), T(p.y), T(p.z)};
        reach = std::max(reach, math::norm(V3{T(p.x), T(p.y), T(p.z)} - motion.pivot));
      }
      h_tri_.push_back(t);
      h_tri_wall_.push_back(static_cast<unsigned>(wall_info_.size()));
    }
    w.reach = reach;
    wall_info_.push_back(w);
    return static_cast<unsigned>(wall_info_.size() - 1);
  }

 protected:
  struct WallHost {
    std::string name;
    unsigned material = 0;
    WallMotion<T> motion;
    unsigned first = 0;
    T reach = 0;  // largest distance of a vertex from the pivot, m
  };

  void require_building(const char* what) const {
    if (built_) throw std::logic_error(std::string(what) + " is only allowed before initialize()");
  }

  bool built_ = false;  // set by initialize(): the model is on the backend
  std::vector<contact::Material> materials_;
  std::vector<contact::PairOverride> overrides_;
  BondParams bond_params_{};

  // host staging
  std::vector<V3> h_x_, h_v_, h_w_, h_fext_;
  std::vector<T> h_r_;
  std::vector<unsigned> h_mat_;
  std::vector<unsigned char> h_flags_;
  std::vector<WaterCell<T>> h_cell_;  // empty: no element is a sheet cell
  std::vector<std::pair<Index, Index>> h_bonds_;
  std::vector<Triangle<T>> h_tri_;
  std::vector<unsigned> h_tri_wall_;
  std::vector<WallHost> wall_info_;
};

}  // namespace icedem
