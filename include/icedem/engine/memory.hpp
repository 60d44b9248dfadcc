// SPDX-License-Identifier: MIT
// The memory a model needs, counted from the columns of engine/state.hpp before anything is
// allocated, and a check against the memory the machine has, so that a model too large for it
// is refused with its size instead of dying in std::bad_alloc minutes into the build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "icedem/core/types.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/neighbor/history.hpp"
#include "icedem/shapes/concepts.hpp"
#include "icedem/water/water.hpp"

#if defined(__CUDACC__)
#include <cuda_runtime_api.h>
#endif

namespace icedem {

/// What sizes a model.
struct ModelCounts {
  double elements = 0;        ///< spheres (or bodies)
  double bonds = 0;           ///< parallel bonds
  double pairs = 0;           ///< contact-pair capacity: candidates within cutoff + skin, bonded pairs excluded
  double wall_triangles = 0;  ///< triangles of all walls
  double wall_rows = 0;       ///< element-wall candidate rows (an element near a wall: one per triangle in reach)
  double table_bytes = 0;     ///< a tabled shape's table shared by its elements (a polyhedron's cores), bytes
};

/// Bytes per element, bond, contact pair and wall triangle of the backend's columns, for scalar
/// T, bond state BondState and contact history History: each term one column of
/// engine/state.hpp or neighbor/pair_list.hpp, what Simulation::device_bytes() sums at their
/// capacity (tests/unit/test_limits.cpp: within 1 % on a small sheet). Not counted: the
/// element-wall candidate rows, a strip of elements along each wall (the cone's CI sheet
/// between its side walls, 5 mm off the cone: 77 rows, 4 % of its bytes), each wall's motion,
/// grid and box, and the reductions' scratch.
template <class T, class BondState, class History>
struct ColumnBytes {
  using V3 = math::Vec3<T>;
  /// ElementColumns: x, v, w, f, t, f_ext, x_ref (7 Vec3), radius, mass, inv_mass, inv_inertia
  /// (4 T), material, flags, water_cell; the cell index: key, sorted id, and a cell's begin and
  /// end counted once per element (the grid has up to 4 cells per element, CellGrid::make in
  /// Simulation::rebuild; a dense sheet about 0.5); the rows by element of the contact list and its
  /// previous copy (offset, offset_j each), of the bonds (offset, offset_j) and of the wall
  /// contacts and their previous copy (offset, old_offset).
  static constexpr std::size_t element = 7 * sizeof(V3) + 4 * sizeof(T) + sizeof(unsigned) + sizeof(unsigned char) +
                                         sizeof(WaterCell<T>) + sizeof(CellId) + 3 * sizeof(Index) +
                                         8 * sizeof(PairIndex);
  /// BondColumns: i, j, by_j, state, out (force, torque_i, energy), the contact history of a
  /// broken bond's pair, break_step (32 bits), break_point.
  static constexpr std::size_t bond = 2 * sizeof(Index) + sizeof(PairIndex) + sizeof(BondState) + 2 * sizeof(V3) +
                                      sizeof(T) + sizeof(History) + sizeof(std::uint32_t) + sizeof(V3);
  /// ContactColumns: rows i, j, by_j and those of the previous rebuild, history and
  /// old_history, out (force, torque_i, energy).
  static constexpr std::size_t pair =
      2 * (2 * sizeof(Index) + sizeof(PairIndex)) + 2 * sizeof(History) + 2 * sizeof(V3) + sizeof(T);
  /// WallColumns: reference and current placement, wall_of, and one entry of the wall's
  /// triangle grid (a triangle in several grid cells has more: the cone's have 2.6).
  static constexpr std::size_t triangle = 2 * sizeof(Triangle<T>) + 2 * sizeof(unsigned);
  /// WallColumns per element-wall row: its triangle and that of the previous rebuild, a history
  /// slot and its previous copy, the force and moment on the wall and the torque on the element,
  /// and (at most) one entry of the list of triangles the rows name.
  static constexpr std::size_t wall_row = 3 * sizeof(unsigned) + 2 * sizeof(History) + 3 * sizeof(V3);
  /// The host's copies while a model is built and initialised (engine/model.hpp: x, v, w, f_ext,
  /// radius, material, flags, water cell; initialize(): mass, inv_mass, inv_inertia), and the
  /// builder's packing (centre, radius and water cell in double) before it is added.
  static constexpr std::size_t host_element = 4 * sizeof(V3) + sizeof(T) + sizeof(unsigned) + sizeof(unsigned char) +
                                              sizeof(WaterCell<T>) + 3 * sizeof(T) + sizeof(math::Vec3<double>) +
                                              sizeof(double) + sizeof(WaterCell<double>);
  /// The host's bond list (two ids) and initialize()'s rows of ends and states.
  static constexpr std::size_t host_bond = 2 * sizeof(Index) + 2 * sizeof(Index) + sizeof(BondState);
};

/// Bytes a model needs: on the host (its build copies, and the columns too where the backend
/// keeps them in host memory: Serial, Omp) and on the device (the columns).
struct MemoryEstimate {
  double host_bytes = 0;
  double device_bytes = 0;
};

/// ColumnBytes of the columns of the Simulation type Sim, with what its shape adds to a
/// sphere's rows: an oriented shape's orientation and principal inverse inertia (and their host
/// copies), a per-element geometry row (a polyhedron's core), K = contacts_per_pair history
/// slots per pair (keyed when K > 1, with the pair's status) and wall_slots per wall row (with
/// the row's status when the shape meets walls by its features); what device_bytes() sums.
template <class Sim>
struct SimulationColumnBytes {
  using T = typename Sim::T;
  using Sphere = ColumnBytes<T, typename Sim::BondState, typename Sim::History>;
  using Status = shapes::PairStatus<T>;
  static constexpr bool oriented = Sim::Shape::oriented;
  static constexpr std::size_t orientation = oriented ? sizeof(math::Quat<T>) + sizeof(math::Vec3<T>) : 0;
  static constexpr std::size_t row = Sim::geometry_row ? sizeof(typename Sim::Geometry) : 0;
  static constexpr std::size_t element = Sphere::element + orientation + row;
  static constexpr std::size_t bond = Sphere::bond;
  static constexpr std::size_t pair = Sphere::pair - 2 * sizeof(typename Sim::History) +
                                      2 * Sim::contacts_per_pair * sizeof(typename Sim::PairSlot) +
                                      (Sim::contacts_per_pair > 1 ? sizeof(Status) : 0);
  static constexpr std::size_t triangle = Sphere::triangle;
  static constexpr std::size_t wall_row = Sphere::wall_row - 2 * sizeof(typename Sim::History) +
                                          2 * Sim::wall_slots * sizeof(typename Sim::WallSlot) +
                                          (shapes::wall_features_of<typename Sim::Shape>() ? sizeof(Status) : 0);
  static constexpr std::size_t host_element = Sphere::host_element + (oriented ? sizeof(math::Quat<T>) : 0) + row;
  static constexpr std::size_t host_bond = Sphere::host_bond;
};

/// Bytes held by the arrays of a shape's table (a Columns with zip: shapes::TabledShape), at
/// their sizes.
template <class Columns>
double shape_table_bytes(const Columns& c) {
  double b = 0;
  c.zip(c, [&b](const auto& v, const auto&) {
    b += double(v.size()) * double(sizeof(typename std::decay_t<decltype(v)>::value_type));
  });
  return b;
}

/// Whether the programs of this build keep their columns in host memory: the host backends
/// (Serial, Omp) do; a CUDA build's (.cu) programs run on the CUDA backend, in device memory.
#if defined(__CUDACC__)
inline constexpr bool columns_in_host_memory = false;
#else
inline constexpr bool columns_in_host_memory = true;
#endif

/// The estimate for counts n with the column sizes of B (ColumnBytes or SimulationColumnBytes);
/// device_is_host for the backends whose vectors live in host memory. A shape's table lives on
/// the device and, as the builder's copy, on the host.
template <class B>
MemoryEstimate estimate_memory_of(const ModelCounts& n, bool device_is_host) {
  const double device = n.elements * double(B::element) + n.bonds * double(B::bond) + n.pairs * double(B::pair) +
                        n.wall_triangles * double(B::triangle) + n.wall_rows * double(B::wall_row) + n.table_bytes;
  const double host = n.elements * double(B::host_element) + n.bonds * double(B::host_bond) + n.table_bytes;
  return {device_is_host ? host + device : host, device};
}

/// The estimate for counts n with the column sizes of ColumnBytes<T, BondState, History>.
template <class T, class BondState, class History>
MemoryEstimate estimate_memory(const ModelCounts& n, bool device_is_host) {
  return estimate_memory_of<ColumnBytes<T, BondState, History>>(n, device_is_host);
}

/// The host memory available to a new process, bytes: MemAvailable of /proc/meminfo (Linux);
/// none where it cannot be read (then nothing is checked).
inline std::optional<double> available_host_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kib * 1024.0;
  }
  return std::nullopt;
}

/// The device memory free to this process, bytes: cudaMemGetInfo's free bytes in a CUDA build
/// (.cu); none elsewhere, or where the call fails (then nothing is checked).
inline std::optional<double> available_device_bytes() {
#if defined(__CUDACC__)
  std::size_t free = 0, total = 0;
  if (cudaMemGetInfo(&free, &total) == cudaSuccess) return double(free);
#endif
  return std::nullopt;
}

namespace detail {
/// "the model needs about X GB of <memory> (what), <has> Y GB <where>; advice", or none when
/// `needed` fits `available` (or available is unknown).
inline std::optional<std::string> shortfall(double needed, std::optional<double> available, const std::string& what,
                                            const std::string& advice, const char* memory, const char* has,
                                            const char* where) {
  if (!available || !(needed > *available)) return std::nullopt;
  char b[200];
  std::snprintf(b, sizeof b, "the model needs about %.3g GB of %s (", needed / 1e9, memory);
  std::string m = b;
  m += what;
  std::snprintf(b, sizeof b, "), %s %.3g GB %s; ", has, *available / 1e9, where);
  return m + b + advice;
}
}  // namespace detail

/// The refusal for a model of `needed` host bytes on a machine with `available` bytes, or none
/// when it fits (or available is unknown): "the model needs about X GB of host memory (what),
/// this machine has Y GB available; advice".
inline std::optional<std::string> memory_shortfall(double needed, std::optional<double> available,
                                                   const std::string& what, const std::string& advice) {
  return detail::shortfall(needed, available, what, advice, "host memory", "this machine has",
                           "available (MemAvailable, /proc/meminfo)");
}

/// The same for `needed` device bytes on a GPU with `available` free bytes.
inline std::optional<std::string> device_memory_shortfall(double needed, std::optional<double> available,
                                                          const std::string& what, const std::string& advice) {
  return detail::shortfall(needed, available, what, advice, "device memory", "the GPU has", "free (cudaMemGetInfo)");
}

/// Throws Error (std::invalid_argument, or a program's parameter error) with memory_shortfall's
/// message when the estimate's host bytes exceed the available memory, or with
/// device_memory_shortfall's when its device bytes exceed the device's free memory.
template <class Error = std::invalid_argument>
void require_memory(const MemoryEstimate& e, const std::string& what, const std::string& advice,
                    std::optional<double> available = available_host_bytes(),
                    std::optional<double> device_available = available_device_bytes()) {
  if (auto m = memory_shortfall(e.host_bytes, available, what, advice)) throw Error(*m);
  if (auto m = device_memory_shortfall(e.device_bytes, device_available, what, advice)) throw Error(*m);
}

}  // namespace icedem
