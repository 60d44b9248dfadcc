// SPDX-License-Identifier: MIT
// VTK XML writers for ParaView: particles (.vtu), bonds and wall meshes (.vtp), time-series index (.pvd).
#pragma once

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "icedem/core/types.hpp"
#include "icedem/geometry/mesh.hpp"
#include "icedem/io/file.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::io {

/// How DataArray contents are stored in a VTK XML file.
enum class VtkEncoding {
  ascii,   ///< readable text, shortest round-trip doubles (exact); non-finite values as nan / inf
  base64,  ///< inline base64 of the raw bytes: exact, about half the size of text, faster to read
};

/// A named array attached to the points or the cells of a dataset: one scalar (double), one
/// 3-vector or one integer (ids, flags, counts) per point or cell. Quantities in SI units.
struct DataField {
  /// Array name shown in ParaView, e.g. "velocity" (unit belongs in the documentation, not the name).
  std::string name;
  /// The values, one per point or cell.
  std::variant<std::vector<double>, std::vector<math::Vec3<double>>, std::vector<std::int64_t>> data;

  /// Number of tuples (points or cells covered).
  [[nodiscard]] std::size_t size() const {
    return std::visit([](const auto& v) { return v.size(); }, data);
  }

  /// Scalar field from any arithmetic values (converted to double).
  template <class T>
  [[nodiscard]] static DataField scalars(std::string name, const std::vector<T>& values) {
    static_assert(std::is_arithmetic_v<T>);
    return {std::move(name), std::vector<double>(values.begin(), values.end())};
  }
  /// Vector field from Vec3 of any scalar type (converted to double).
  template <class T>
  [[nodiscard]] static DataField vectors(std::string name, const std::vector<math::Vec3<T>>& values) {
    std::vector<math::Vec3<double>> v;
    v.reserve(values.size());
    for (const auto& a : values) v.push_back({double(a.x), double(a.y), double(a.z)});
    return {std::move(name), std::move(v)};
  }
  /// Integer field from any integral values (bool, uint8 flags, Index ids; stored as Int64).
  template <class T>
  [[nodiscard]] static DataField integers(std::string name, const std::vector<T>& values) {
    static_assert(std::is_integral_v<T>);
    std::vector<std::int64_t> v;
    v.reserve(values.size());
    for (const auto& a : values) v.push_back(static_cast<std::int64_t>(a));
    return {std::move(name), std::move(v)};
  }
};

/// Data attached to points (particles, mesh vertices).
using PointField = DataField;
/// Data attached to cells (bonds, triangles).
using CellField = DataField;

namespace detail {

inline std::string xml_escape(std::string_view s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      case '\'':
        r += "&apos;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

inline void base64_encode(std::string& out, const unsigned char* p, std::size_t n) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8) | p[i + 2];
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < n) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (i + 1 < n ? std::uint32_t(p[i + 1]) << 8 : 0u);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < n ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
}

template <class T>
void append_text(std::string& out, T x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x);
  out.append(buf, res.ptr);
}

template <class T>
constexpr std::string_view vtk_type_name() {
  if constexpr (std::is_same_v<T, double>)
    return "Float64";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return "Int64";
  else {
    static_assert(std::is_same_v<T, std::uint8_t>);
    return "UInt8";
  }
}

/// Writes one <DataArray> element. Base64 data is the 64-bit byte count followed by the values,
/// encoded as one stream (header_type="UInt64" in the file header), as VTK's reader expects.
template <class T>
void write_data_array(std::ostream& os, std::string_view name, int components, const std::vector<T>& values,
                      VtkEncoding enc) {
  os << "        <DataArray type=\"" << vtk_type_name<T>() << "\"";
  if (!name.empty()) os << " Name=\"" << xml_escape(name) << "\"";
  os << " NumberOfComponents=\"" << components << "\" format=\"" << (enc == VtkEncoding::ascii ? "ascii" : "binary")
     << "\">\n";
  std::string text;
  if (enc == VtkEncoding::ascii) {
    // One tuple per line for vectors, a few values per line otherwise: readable and diff-friendly.
    const std::size_t per_line = components > 1 ? static_cast<std::size_t>(components) : 8;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i % per_line == 0)
        text += i == 0 ? "          " : "\n          ";
      else
        text += ' ';
      append_text(text, values[i]);
    }
  } else {
    const std::uint64_t bytes = values.size() * sizeof(T);
    std::vector<unsigned char> raw(sizeof(bytes) + bytes);
    std::memcpy(raw.data(), &bytes, sizeof(bytes));
    if (bytes > 0) std::memcpy(raw.data() + sizeof(bytes), values.data(), bytes);
    text = "          ";
    base64_encode(text, raw.data(), raw.size());
  }
  if (!values.empty() || enc == VtkEncoding::base64) os << text << '\n';  // base64 always has its byte count
  os << "        </DataArray>\n";
}

inline std::vector<double> flatten(const std::vector<math::Vec3<double>>& v) {
  std::vector<double> flat;
  flat.reserve(3 * v.size());
  for (const auto& a : v) {
    flat.push_back(a.x);
    flat.push_back(a.y);
    flat.push_back(a.z);
  }
  return flat;
}

inline void check_fields(const std::filesystem::path& path, const std::vector<DataField>& fields, std::size_t n,
                         std::string_view what) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto& f = fields[i];
    if (f.name.empty())
      throw std::invalid_argument("VTK " + path.string() + ": a " + std::string(what) + " field has no name");
    if (f.size() != n)
      throw std::invalid_argument("VTK " + path.string() + ": field \"" + f.name + "\" has " +
                                  std::to_string(f.size()) + " values for " + std::to_string(n) + " " +
                                  std::string(what) + "s");
    for (std::size_t j = 0; j < i; ++j)
      if (fields[j].name == f.name)
        throw std::invalid_argument("VTK " + path.string() + ": field \"" + f.name + "\" twice");
  }
}

inline void write_fields(std::ostream& os, std::string_view tag, const std::vector<DataField>& fields,
                         VtkEncoding enc) {
  os << "      <" << tag << ">\n";
  for (const auto& f : fields) {
    std::visit(
        [&](const auto& v) {
          using V = typename std::decay_t<decltype(v)>::value_type;
          if constexpr (std::is_same_v<V, math::Vec3<double>>)
            write_data_array(os, f.name, 3, flatten(v), enc);
          else
            write_data_array(os, f.name, 1, v, enc);
        },
        f.data);
  }
  os << "      </" << tag << ">\n";
}

inline void write_points(std::ostream& os, const std::vector<math::Vec3<double>>& points, VtkEncoding enc) {
  os << "      <Points>\n";
  write_data_array(os, "", 3, flatten(points), enc);
  os << "      </Points>\n";
}

/// Cell connectivity of cells that all have `k` points: connectivity and offsets arrays.
template <std::size_t K>
void write_topology(std::ostream& os, std::string_view tag, const std::vector<std::array<Index, K>>& cells,
                    VtkEncoding enc) {
  std::vector<std::int64_t> connectivity, offsets;
  connectivity.reserve(K * cells.size());
  offsets.reserve(cells.size());
  for (const auto& c : cells) {
    for (Index i : c) connectivity.push_back(static_cast<std::int64_t>(i));
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  os << "      <" << tag << ">\n";
  write_data_array(os, "connectivity", 1, connectivity, enc);
  write_data_array(os, "offsets", 1, offsets, enc);
  os << "      </" << tag << ">\n";
}

template <std::size_t K>
void check_cells(const std::filesystem::path& path, const std::vector<std::array<Index, K>>& cells,
                 std::size_t n_points) {
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (Index i : cells[c])
      if (i >= n_points)
        throw std::invalid_argument("VTK " + path.string() + ": cell " + std::to_string(c) + " refers to point " +
                                    std::to_string(i) + " of " + std::to_string(n_points));
}

/// VTKFile start tag; header_type="UInt64" sizes the byte count that precedes base64 data.
inline void write_file_header(std::ostream& os, std::string_view type) {
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type << "\" version=\"1.0\" byte_order=\""
     << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian") << "\" header_type=\"UInt64\">\n";
}

/// Writes through a temporary file renamed into place (io::write_file_atomically), so a reader (ParaView watching the
/// folder) or a run killed mid-write never sees a half-written file. Creates missing parent directories.
inline void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& body) {
  write_file_atomically(path, body);
}

}  // namespace detail

/// Writes particles as an unstructured grid of VTK_VERTEX cells (.vtu), one per position (m), with
/// one value of each field per particle. Throws std::invalid_argument if a field's length differs
/// from the number of positions, std::runtime_error on I/O failure.
inline void write_points_vtu(const std::filesystem::path& path, const std::vector<math::Vec3<double>>& positions,
                             const std::vector<PointField>& fields = {}, VtkEncoding enc = VtkEncoding::ascii) {
  detail::check_fields(path, fields, positions.size(), "point");
  detail::write_atomically(path, [&](std::ostream& os) {
    const std::size_t n = positions.size();
    detail::write_file_header(os, "UnstructuredGrid");
    os << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n";
    detail::write_fields(os, "PointData", fields, enc);
    detail::write_points(os, positions, enc);
    std::vector<std::int64_t> connectivity(n), offsets(n);
    for (std::size_t i = 0; i < n; ++i) {
      connectivity[i] = static_cast<std::int64_t>(i);
      offsets[i] = static_cast<std::int64_t>(i + 1);
    }
    constexpr std::uint8_t vtk_vertex = 1;  // VTK cell type id of a single point
    os << "      <Cells>\n";
    detail::write_data_array(os, "connectivity", 1, connectivity, enc);
    detail::write_data_array(os, "offsets", 1, offsets, enc);
    detail::write_data_array(os, "types", 1, std::vector<std::uint8_t>(n, vtk_vertex), enc);
    os << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  });
}

/// Writes bonds as poly-data lines (.vtp) between points (m), with one value of each cell field per
/// line (e.g. force in N, broken flag). Throws std::invalid_argument for an index past the points or
/// a field of the wrong length.
inline void write_lines_vtp(const std::filesystem::path& path, const std::vector<math::Vec3<double>>& points,
                            const std::vector<std::array<Index, 2>>& lines,
                            const std::vector<CellField>& cell_fields = {}, VtkEncoding enc = VtkEncoding::ascii) {
  detail::check_cells(path, lines, points.size());
  detail::check_fields(path, cell_fields, lines.size(), "cell");
  detail::write_atomically(path, [&](std::ostream& os) {
    detail::write_file_header(os, "PolyData");
    os << "  <PolyData>\n    <Piece NumberOfPoints=\"" << points.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\""
       << lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    detail::write_fields(os, "CellData", cell_fields, enc);
    detail::write_points(os, points, enc);
    detail::write_topology(os, "Lines", lines, enc);
    os << "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  });
}

/// Writes a wall's triangle mesh (vertices in m) as poly-data polygons (.vtp), with optional cell
/// fields (one value per triangle, e.g. pressure in Pa). Throws like write_lines_vtp.
inline void write_mesh_vtp(const std::filesystem::path& path, const geometry::TriangleMesh& mesh,
                           const std::vector<CellField>& cell_fields = {}, VtkEncoding enc = VtkEncoding::ascii) {
  detail::check_cells(path, mesh.triangles, mesh.vertices.size());
  detail::check_fields(path, cell_fields, mesh.triangles.size(), "cell");
  detail::write_atomically(path, [&](std::ostream& os) {
    detail::write_file_header(os, "PolyData");
    os << "  <PolyData>\n    <Piece NumberOfPoints=\"" << mesh.vertices.size()
       << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << mesh.triangles.size()
       << "\">\n";
    detail::write_fields(os, "CellData", cell_fields, enc);
    detail::write_points(os, mesh.vertices, enc);
    detail::write_topology(os, "Polys", mesh.triangles, enc);
    os << "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  });
}

/// Writes polygons of any number of corners as poly data (.vtp), in VTK's own layout: polygon k
/// has the corners connectivity[offsets[k - 1]], ..., connectivity[offsets[k] - 1] (offsets[-1]
/// = 0), each an index of `points` (m), in the order that makes its normal point outward by the
/// right-hand rule; one value of each cell field per polygon, of each point field per point.
/// Throws std::invalid_argument for offsets that do not rise to connectivity.size() in steps of
/// >= 3 corners, an index past the points, or a field of the wrong length.
inline void write_polygons_vtp(const std::filesystem::path& path, const std::vector<math::Vec3<double>>& points,
                               const std::vector<Index>& connectivity, const std::vector<Index>& offsets,
                               const std::vector<CellField>& cell_fields = {},
                               const std::vector<PointField>& point_fields = {}, VtkEncoding enc = VtkEncoding::ascii) {
  std::size_t begin = 0;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    if (!(offsets[k] >= begin + 3 && offsets[k] <= connectivity.size()))
      throw std::invalid_argument("VTK " + path.string() + ": polygon " + std::to_string(k) + " ends at offset " +
                                  std::to_string(offsets[k]) + " after " + std::to_string(begin) +
                                  " (at least 3 corners, at most " + std::to_string(connectivity.size()) + ")");
    begin = offsets[k];
  }
  if (begin != connectivity.size())
    throw std::invalid_argument("VTK " + path.string() + ": the polygons use " + std::to_string(begin) + " of " +
                                std::to_string(connectivity.size()) + " connectivity entries");
  for (std::size_t c = 0; c < connectivity.size(); ++c)
    if (connectivity[c] >= points.size())
      throw std::invalid_argument("VTK " + path.string() + ": connectivity entry " + std::to_string(c) +
                                  " refers to point " + std::to_string(connectivity[c]) + " of " +
                                  std::to_string(points.size()));
  detail::check_fields(path, cell_fields, offsets.size(), "cell");
  detail::check_fields(path, point_fields, points.size(), "point");
  detail::write_atomically(path, [&](std::ostream& os) {
    detail::write_file_header(os, "PolyData");
    os << "  <PolyData>\n    <Piece NumberOfPoints=\"" << points.size()
       << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << offsets.size()
       << "\">\n";
    detail::write_fields(os, "PointData", point_fields, enc);
    detail::write_fields(os, "CellData", cell_fields, enc);
    detail::write_points(os, points, enc);
    os << "      <Polys>\n";
    detail::write_data_array(os, "connectivity", 1, std::vector<std::int64_t>(connectivity.begin(), connectivity.end()),
                             enc);
    detail::write_data_array(os, "offsets", 1, std::vector<std::int64_t>(offsets.begin(), offsets.end()), enc);
    os << "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  });
}

/// One frame of a time series: simulated time (s) and file path relative to the .pvd.
struct PvdEntry {
  double time;       ///< simulated time, s
  std::string file;  ///< path of the frame, relative to the .pvd's folder, '/' separated
};

/// Time-series index for ParaView: one `<group>.pvd` collection per dataset group ("particles",
/// "bonds", "walls"), all in one folder. Each add() rewrites that group's .pvd (atomically), so a run
/// interrupted at any point leaves a valid index of every frame written so far.
///
/// One collection per group rather than one for all: ParaView's PVD reader merges every dataset that
/// shares a time step into one multiblock output, so a group written less often (walls that do not
/// move, written once) would vanish at the other steps; separate collections stay plain time series,
/// each its own pipeline source.
class PvdIndex {
 public:
  /// Index whose .pvd files live in directory (created on the first add).
  explicit PvdIndex(std::filesystem::path directory) : directory_(std::move(directory)) {}

  /// Records that file holds group at simulated time t (s) and rewrites `<group>.pvd`. Adding a time
  /// already listed for the group replaces that frame (a rewritten frame, e.g. after a resume).
  /// Throws std::invalid_argument for a non-finite time or a group name that is not a plain file stem.
  void add(const std::string& group, double t, const std::filesystem::path& file) {
    if (!std::isfinite(t)) throw std::invalid_argument("PvdIndex: time of " + file.string() + " is not finite");
    check_group(group);
    std::error_code ec;
    std::filesystem::path rel = std::filesystem::relative(file, directory_, ec);
    if (ec || rel.empty()) rel = std::filesystem::absolute(file);
    auto& list = groups_[group];
    PvdEntry entry{t, rel.generic_string()};
    bool replaced = false;
    for (auto& e : list)
      if (e.time == t) {
        e = entry;
        replaced = true;
      }
    if (!replaced) list.push_back(std::move(entry));
    write(group);
  }

  /// `<directory>/<group>_<n>.<extension>` with n the number of frames the group has (six digits),
  /// the naming that keeps frames sorted in a file browser. extension without the dot ("vtu").
  [[nodiscard]] std::filesystem::path next_frame_path(const std::string& group, std::string_view extension) const {
    check_group(group);
    const auto it = groups_.find(group);
    const std::size_t n = it == groups_.end() ? 0 : it->second.size();
    std::string number = std::to_string(n);
    if (number.size() < 6) number.insert(0, 6 - number.size(), '0');
    return directory_ / (group + "_" + number + "." + std::string(extension));
  }

  /// The collection file of a group: `<directory>/<group>.pvd`.
  [[nodiscard]] std::filesystem::path pvd_path(const std::string& group) const { return directory_ / (group + ".pvd"); }

  /// Frames recorded for group, in the order added (empty if none).
  [[nodiscard]] const std::vector<PvdEntry>& entries(const std::string& group) const {
    static const std::vector<PvdEntry> none;
    const auto it = groups_.find(group);
    return it == groups_.end() ? none : it->second;
  }

  /// Names of the groups that have frames, sorted.
  [[nodiscard]] std::vector<std::string> groups() const {
    std::vector<std::string> names;
    for (const auto& [name, list] : groups_) names.push_back(name);
    return names;
  }

 private:
  static void check_group(const std::string& group) {
    if (group.empty() || group.find_first_of("/\\:*?\"<>| ") != std::string::npos)
      throw std::invalid_argument("PvdIndex: group name \"" + group + "\" must be a plain file stem");
  }

  void write(const std::string& group) const {
    const auto& list = groups_.at(group);
    detail::write_atomically(pvd_path(group), [&](std::ostream& os) {
      os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\""
         << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian") << "\">\n  <Collection>\n";
      for (const auto& e : list) {
        std::string t;
        detail::append_text(t, e.time);
        os << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << detail::xml_escape(e.file)
           << "\"/>\n";
      }
      os << "  </Collection>\n</VTKFile>\n";
    });
  }

  std::filesystem::path directory_;
  std::map<std::string, std::vector<PvdEntry>> groups_;
};

}  // namespace icedem::io
