// SPDX-License-Identifier: MIT
// ParaView frames of a simulation: particles (.vtu), bonds and walls (.vtp), one .pvd index.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "icedem/io/vtk.hpp"
#include "icedem/math/quat.hpp"

namespace icedem::io {

/// Writes frame k of a simulation into `dir` and keeps `dir/particles.pvd` (spheres) or
/// `floes.pvd` (polyhedra), `bonds.pvd` and `wall<k>.pvd` valid after every frame. Spheres are
/// points with their radius; a shape with a table of oriented convex cores (a DilatedPolyhedron)
/// is each element's core faces as polygons in the world frame, the dilation r in the cell field
/// `dilation` (the dilated body is the core grown by r); walls are their triangles. Host-side:
/// one copy of the state per frame, never inside a kernel.
class FrameWriter {
 public:
  FrameWriter(std::filesystem::path dir, std::string prefix = "frame")
      : dir_(std::move(dir)), prefix_(std::move(prefix)), index_(dir_) {
    std::filesystem::create_directories(dir_);
  }

  template <class Sim>
  void write(const Sim& sim) {
    const auto s = sim.state();
    const std::size_t n = s.x.size();
    std::vector<math::Vec3<double>> x(n), v(n), f(n);
    std::vector<double> radius(n), force(n);
    std::vector<std::int64_t> id(n), intact(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] = {double(s.x[k].x), double(s.x[k].y), double(s.x[k].z)};
      v[k] = {double(s.v[k].x), double(s.v[k].y), double(s.v[k].z)};
      f[k] = {double(s.f[k].x), double(s.f[k].y), double(s.f[k].z)};
      radius[k] = double(s.radius[k]);
      force[k] = math::norm(f[k]);
      id[k] = static_cast<std::int64_t>(k);
    }
    const auto ends = sim.bond_ends();
    std::vector<std::array<Index, 2>> lines(ends.size());
    std::vector<std::int64_t> broken(ends.size());
    std::vector<double> tension(ends.size());
    if constexpr (bonded<Sim>) {
      const auto states = sim.bond_states();
      for (std::size_t b = 0; b < ends.size(); ++b) {
        lines[b] = {ends[b].first, ends[b].second};
        const bool ok = states[b].mode == bonds::BreakMode::intact;
        broken[b] = ok ? 0 : 1;
        if (ok) {
          ++intact[ends[b].first];
          ++intact[ends[b].second];
          using Law = typename Sim::BondLaw;
          const double len = math::norm(x[ends[b].second] - x[ends[b].first]);
          tension[b] = ok ? double(Law::kn(sim.bond_params(), states[b]) * Law::area(states[b].radius)) *
                                (len - double(states[b].length0))
                          : 0.0;
        }
      }
    }
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06zu", prefix_.c_str(), frame_);
    const double t = double(sim.time());
    if constexpr (polyhedra<Sim>) {
      const auto floes = dir_ / (std::string(name) + "_floes.vtp");
      write_polyhedra(sim, floes, x, v, f, id);
      index_.add("floes", t, floes);
    } else {
      const auto particles = dir_ / (std::string(name) + ".vtu");
      write_points_vtu(particles, x,
                       {DataField::vectors("velocity", v), DataField::vectors("force", f),
                        DataField::scalars("force_magnitude", force), DataField::scalars("radius", radius),
                        DataField::integers("id", id), DataField::integers("intact_bonds", intact)});
      index_.add("particles", t, particles);
    }
    if (!lines.empty()) {
      const auto bonds_file = dir_ / (std::string(name) + "_bonds.vtp");
      write_lines_vtp(bonds_file, x, lines,
                      {DataField::integers("broken", broken), DataField::scalars("tension", tension)});
      index_.add("bonds", t, bonds_file);
    }
    for (unsigned w = 0; w < sim.wall_count(); ++w) {
      const auto tris = sim.wall_triangles(w);
      geometry::TriangleMesh mesh{sim.wall_name(w), {}, {}};
      for (const auto& tri : tris) {
        const Index base = static_cast<Index>(mesh.vertices.size());
        for (int c = 0; c < 3; ++c) {
          const auto& p = c == 0 ? tri.a : (c == 1 ? tri.b : tri.c);
          mesh.vertices.push_back({double(p.x), double(p.y), double(p.z)});
        }
        mesh.triangles.push_back({base, base + 1, base + 2});
      }
      const auto wall_file = dir_ / (std::string(name) + "_wall" + std::to_string(w) + ".vtp");
      write_mesh_vtp(wall_file, mesh);
      index_.add("wall" + std::to_string(w), t, wall_file);
    }
    ++frame_;
  }

  std::size_t frames() const { return frame_; }

 private:
  /// A shape of oriented cores in a table: its table's core(c) gives the body-frame vertices and
  /// face loops, radius[c] the dilation (shapes::DilatedPolyhedron); the writer knows it by that.
  template <class Sim>
  static constexpr bool polyhedra = requires(const Sim& sim) {
    sim.shape_table().core(sim.element_geometry(Index{}).core).face_vertices;
    sim.shape_table().radius;
    sim.orientations();
  };
  /// A bond law with a stiffness and a state that can break (not bonds::NoBond).
  template <class Sim>
  static constexpr bool bonded = requires(const Sim& sim, const typename Sim::BondState& st) {
    Sim::BondLaw::kn(sim.bond_params(), st);
    st.mode;
  };

  /// The cores of a polyhedron simulation's elements as polygons (write_polygons_vtp): element
  /// k's vertices x_k + R(q_k) v (m), each of its faces one polygon, counter-clockwise seen from
  /// outside; per polygon its element's id, velocity (m/s), force (N), spin (rad/s) and
  /// dilation r (m), so that ParaView can colour or threshold whole floes.
  template <class Sim>
  static void write_polyhedra(const Sim& sim, const std::filesystem::path& file,
                              const std::vector<math::Vec3<double>>& x, const std::vector<math::Vec3<double>>& v,
                              const std::vector<math::Vec3<double>>& f, const std::vector<std::int64_t>& id) {
    const auto table = sim.shape_table();
    const auto q = sim.orientations();
    const auto w = sim.state().w;
    std::vector<math::Vec3<double>> points, cell_v, cell_f, cell_w;
    std::vector<Index> connectivity, offsets;
    std::vector<double> cell_r;
    std::vector<std::int64_t> cell_id;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const auto row = sim.element_geometry(static_cast<Index>(k));
      const auto core = table.core(row.core);
      const Index base = static_cast<Index>(points.size());
      for (Index a = 0; a < core.n_vertices; ++a) {
        const auto p = math::rotate(q[k], core.vertices[a]);
        points.push_back(x[k] + math::Vec3<double>{double(p.x), double(p.y), double(p.z)});
      }
      for (Index face = 0; face < core.n_faces; ++face) {
        for (Index c = core.face_begin[face]; c < core.face_begin[face + 1]; ++c)
          connectivity.push_back(base + core.face_vertices[c]);
        offsets.push_back(static_cast<Index>(connectivity.size()));
        cell_id.push_back(id[k]);
        cell_v.push_back(v[k]);
        cell_f.push_back(f[k]);
        cell_w.push_back({double(w[k].x), double(w[k].y), double(w[k].z)});
        cell_r.push_back(double(table.radius[row.core]));
      }
    }
    write_polygons_vtp(file, points, connectivity, offsets,
                       {DataField::integers("id", cell_id), DataField::vectors("velocity", cell_v),
                        DataField::vectors("force", cell_f), DataField::vectors("spin", cell_w),
                        DataField::scalars("dilation", cell_r)});
  }

  std::filesystem::path dir_;
  std::string prefix_;
  PvdIndex index_;
  std::size_t frame_ = 0;
};

}  // namespace icedem::io
