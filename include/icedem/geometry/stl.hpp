// SPDX-License-Identifier: MIT
// STL reading (ASCII or binary, detected) into a welded indexed mesh, and STL writing.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "icedem/geometry/mesh.hpp"
#include "icedem/geometry/mesh_tools.hpp"

namespace icedem::geometry {

/// Vertices of one STL file closer than this fraction of the bounding-box diagonal are merged
/// into one (dimensionless). STL stores each facet's corners separately, so welding is what makes
/// the mesh indexed and its closedness checkable; 1e-9 is far below float32 spacing (~6e-8
/// relative) and far above the round-off of exporters that write doubles, so it merges corners
/// that are meant to be shared and never two vertices a CAD model keeps apart.
inline constexpr double stl_weld_relative_tolerance = 1e-9;

/// The largest coordinate magnitude an STL may hold, m: 1e7 m is more than the Earth's radius
/// (6.4e6 m), so a larger one is a wrong unit or a corrupt file; below it every product the
/// mesh checks form (edge cross products, squared lengths: up to about 1e29 m^4) stays finite.
inline constexpr double stl_max_coordinate = 1e7;

namespace detail {

/// A facet's corners before welding, with where it came from (ASCII line of its 'facet'
/// keyword, or binary triangle index) for error messages.
struct StlSoup {
  std::vector<std::array<math::Vec3<double>, 3>> corners;
  std::vector<std::size_t> origin;
  bool ascii = false;
};

[[noreturn]] inline void stl_fail(const std::string& path, const std::string& message) {
  throw std::runtime_error("icedem::geometry::read_stl: '" + path + "': " + message);
}

inline std::string stl_origin(const StlSoup& soup, std::size_t t) {
  return soup.ascii ? "line " + std::to_string(soup.origin[t]) + " (facet " + std::to_string(t) + ")"
                    : "triangle " + std::to_string(t);
}

inline std::string format_number(double v) {
  // Shortest text that reads back to the same double: ASCII STL written by icedem round-trips.
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

inline std::string format_point(const math::Vec3<double>& p) {
  return "(" + format_number(p.x) + ", " + format_number(p.y) + ", " + format_number(p.z) + ")";
}

/// Merges corners within stl_weld_relative_tolerance * bounding-box diagonal of each other
/// (the first one seen is kept, so vertex order is the order of first use) and refuses
/// triangles of zero area. A hash grid finds every earlier vertex within the tolerance among the
/// 8 cells around a corner; corners that repeat a position already seen (most of them: each
/// vertex of a closed mesh is listed by ~6 facets) skip that search through an exact-position
/// table, which gives the vertex the search would give.
inline TriangleMesh weld_stl(const StlSoup& soup, std::string name, const std::string& path) {
  if (soup.corners.empty()) {
    stl_fail(path, soup.ascii ? "no facets between 'solid' and 'endsolid'; expected at least one facet"
                              : "the header announces 0 triangles; expected at least one");
  }
  static constexpr std::array<const char*, 3> axis{"x", "y", "z"};
  math::Vec3<double> lo = soup.corners[0][0], hi = lo;
  for (std::size_t t = 0; t < soup.corners.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const auto& p = soup.corners[t][c];
      for (int k = 0; k < 3; ++k) {
        if (!(std::abs(p[k]) <= stl_max_coordinate)) {
          stl_fail(path, stl_origin(soup, t) + ": the " + axis[k] + " coordinate of vertex " + std::to_string(c + 1) +
                             " is " + format_number(p[k]) + " m, beyond the " + format_number(stl_max_coordinate) +
                             " m a structure can reach; allowed range [-" + format_number(stl_max_coordinate) + ", " +
                             format_number(stl_max_coordinate) + "] m (is the file in metres?)");
        }
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
  }
  const double tol = stl_weld_relative_tolerance * math::norm(hi - lo);
  // Cells twice the tolerance wide: the ball of radius tol around a corner then reaches, per
  // axis, only its own cell and the neighbour on the nearer side, 8 cells in all. All corners
  // coincide when tol = 0, and any positive cell size puts them in one cell.
  const double cell = tol > 0.0 ? 2.0 * tol : 1.0;

  struct Key {
    std::uint64_t i, j, k;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    static std::uint64_t mix(std::uint64_t x) {  // splitmix64 finalizer: every input bit moves every output bit
      x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
      x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
      return x ^ (x >> 31);
    }
    std::size_t operator()(const Key& c) const { return static_cast<std::size_t>(mix(mix(mix(c.i) ^ c.j) ^ c.k)); }
  };

  TriangleMesh mesh;
  mesh.name = std::move(name);
  mesh.triangles.reserve(soup.corners.size());
  std::unordered_map<Key, std::vector<Index>, KeyHash> grid;
  std::unordered_map<Key, Index, KeyHash> exact;  // bit pattern of a position -> its vertex
  // A closed mesh has about half as many vertices as triangles: sized once, never rehashed.
  grid.reserve(soup.corners.size() / 2 + 1);
  exact.reserve(soup.corners.size() / 2 + 1);
  for (std::size_t t = 0; t < soup.corners.size(); ++t) {
    std::array<Index, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      const auto& p = soup.corners[t][c];
      const Key bits{std::bit_cast<std::uint64_t>(p.x), std::bit_cast<std::uint64_t>(p.y),
                     std::bit_cast<std::uint64_t>(p.z)};
      if (const auto hit = exact.find(bits); hit != exact.end()) {
        // The vertex chosen when this position first came had no earlier one within tol, and
        // later vertices have larger indices, so the search below would choose it again.
        tri[c] = hit->second;
        continue;
      }
      // Cell coordinates lie in [0, 1 / (2 stl_weld_relative_tolerance)] = [0, 5e8]; the
      // neighbour offset -1 wraps in unsigned arithmetic and then names a cell never filled.
      std::array<std::uint64_t, 3> base{}, side{};
      for (int k = 0; k < 3; ++k) {
        const double s = (p[k] - lo[k]) / cell;
        const double f = std::floor(s);
        base[k] = static_cast<std::uint64_t>(f);
        side[k] = s - f < 0.5 ? std::uint64_t(-1) : std::uint64_t(1);
      }
      const Key key{base[0], base[1], base[2]};
      Index found = no_index;
      for (int corner = 0; corner < 8; ++corner) {
        const Key near{base[0] + (corner & 1 ? side[0] : 0), base[1] + (corner & 2 ? side[1] : 0),
                       base[2] + (corner & 4 ? side[2] : 0)};
        const auto it = grid.find(near);
        if (it == grid.end()) continue;
        for (const Index v : it->second) {
          // The smallest index wins so that the result does not depend on cell visiting order.
          if (v < found && math::norm(mesh.vertices[v] - p) <= tol) found = v;
        }
      }
      if (found == no_index) {
        if (mesh.vertices.size() >= std::size_t(no_index)) {
          stl_fail(path, "more distinct vertices than Index can address");
        }
        found = static_cast<Index>(mesh.vertices.size());
        mesh.vertices.push_back(p);
        grid[key].push_back(found);
      }
      exact.emplace(bits, found);
      tri[c] = found;
    }
    const auto& a = mesh.vertices[tri[0]];
    const auto& b = mesh.vertices[tri[1]];
    const auto& c = mesh.vertices[tri[2]];
    const double longest2 = std::max({math::norm2(b - a), math::norm2(c - b), math::norm2(a - c)});
    // |(b - a) x (c - a)| = 2 area; relative to the longest edge squared it is the sine of an
    // angle, so 1e-12 catches collinear corners up to double round-off but keeps thin slivers.
    if (math::norm(math::cross(b - a, c - a)) <= 1e-12 * longest2) {
      stl_fail(path, stl_origin(soup, t) + ": triangle " + format_point(a) + ", " + format_point(b) + ", " +
                         format_point(c) + " m has zero area (corners coincide within " + format_number(tol) +
                         " m or are collinear); expected a triangle with a normal");
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

/// Splits ASCII STL text into whitespace-separated tokens, counting lines for messages.
class StlTokenizer {
 public:
  StlTokenizer(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  /// Next token, or an empty view at the end of the text; line() is then the token's line.
  std::string_view next() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(begin, pos_ - begin);
  }

  /// The rest of the current line, trimmed (the optional name after 'solid' / 'endsolid').
  std::string_view rest_of_line() {
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string_view rest = text_.substr(begin, pos_ - begin);
    while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
    while (!rest.empty() && is_space(rest.back())) rest.remove_suffix(1);
    return rest;
  }

  [[nodiscard]] std::size_t line() const { return line_; }

  [[noreturn]] void fail(const std::string& message) const {
    stl_fail(path_, "line " + std::to_string(line_) + ": " + message);
  }

  /// Consumes a keyword (case-insensitive, as some exporters write upper case) or fails.
  void expect(std::string_view keyword, std::string_view context) {
    const auto tok = next();
    if (!keyword_is(tok, keyword)) {
      fail("expected '" + std::string(keyword) + "' " + std::string(context) + ", found " + quoted(tok));
    }
  }

  /// Parses the next token as a double or fails naming what it should have been.
  double number(const std::string& what) {
    auto tok = next();
    const std::string_view shown = tok;
    if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);  // from_chars rejects a leading '+'
    double v = 0.0;
    const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (tok.empty() || res.ec != std::errc{} || res.ptr != tok.data() + tok.size()) {
      fail("expected a number for " + what + ", found " + quoted(shown));
    }
    return v;
  }

  static bool keyword_is(std::string_view tok, std::string_view keyword) {
    return tok.size() == keyword.size() && std::equal(tok.begin(), tok.end(), keyword.begin(), [](char a, char b) {
             return (a >= 'A' && a <= 'Z' ? char(a - 'A' + 'a') : a) == b;
           });
  }

  static std::string quoted(std::string_view tok) {
    return tok.empty() ? std::string("end of file") : "'" + std::string(tok.substr(0, 40)) + "'";
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

  std::string_view text_;
  const std::string& path_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

/// Parses ASCII STL: one or more 'solid [name] ... endsolid [name]' blocks of
/// 'facet normal nx ny nz / outer loop / vertex x y z (3x) / endloop / endfacet'. The facet
/// normal must be numeric but is ignored: the vertex order (right-hand rule) is the orientation.
inline StlSoup parse_stl_ascii(std::string_view text, const std::string& path, std::string& name) {
  StlSoup soup;
  soup.ascii = true;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark
  StlTokenizer in(text, path);
  in.expect("solid", "at the start of an ASCII STL");
  name = std::string(in.rest_of_line());
  static constexpr std::array<const char*, 3> axis{"x", "y", "z"};
  for (;;) {
    const auto tok = in.next();
    if (StlTokenizer::keyword_is(tok, "endsolid")) {
      in.rest_of_line();
      const auto after = in.next();
      if (after.empty()) break;
      if (!StlTokenizer::keyword_is(after, "solid")) {
        in.fail("expected end of file or another 'solid' after 'endsolid', found " + StlTokenizer::quoted(after));
      }
      in.rest_of_line();
      continue;
    }
    if (!StlTokenizer::keyword_is(tok, "facet")) {
      in.fail("expected 'facet' or 'endsolid', found " + StlTokenizer::quoted(tok));
    }
    const std::size_t facet_line = in.line();
    in.expect("normal", "after 'facet'");
    for (int k = 0; k < 3; ++k) in.number(std::string("the facet normal's ") + axis[k] + " component");
    in.expect("outer", "after the facet normal");
    in.expect("loop", "after 'outer'");
    std::array<math::Vec3<double>, 3> corners{};
    int n_corners = 0;
    for (;;) {
      const auto vtok = in.next();
      if (StlTokenizer::keyword_is(vtok, "endloop")) break;
      if (!StlTokenizer::keyword_is(vtok, "vertex")) {
        in.fail("expected 'vertex' or 'endloop', found " + StlTokenizer::quoted(vtok));
      }
      if (n_corners == 3) {
        in.fail("facet starting at line " + std::to_string(facet_line) +
                " has a 4th 'vertex'; expected exactly 3 vertices, then 'endloop'");
      }
      for (int k = 0; k < 3; ++k) {
        const std::string what =
            std::string("the ") + axis[k] + " coordinate of vertex " + std::to_string(n_corners + 1);
        const double v = in.number(what);
        if (!std::isfinite(v)) in.fail(what + " is " + format_number(v) + "; expected a finite number");
        corners[n_corners][k] = v;
      }
      ++n_corners;
    }
    if (n_corners != 3) {
      in.fail("facet starting at line " + std::to_string(facet_line) + " has " + std::to_string(n_corners) +
              " vertex line(s) before 'endloop'; expected exactly 3 ('vertex x y z')");
    }
    in.expect("endfacet", "after 'endloop'");
    soup.corners.push_back(corners);
    soup.origin.push_back(facet_line);
  }
  return soup;
}

inline std::uint32_t load_le_u32(const char* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) {
    v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  }
  return v;
}

inline void store_le_u32(char* p, std::uint32_t v) {
  if constexpr (std::endian::native == std::endian::big) {
    v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  }
  std::memcpy(p, &v, 4);
}

/// Parses binary STL: 80-byte header, little-endian uint32 count n, then n records of
/// 12 float32 (normal, 3 corners) and a uint16 attribute; the caller has checked the size.
inline StlSoup parse_stl_binary(std::string_view bytes, const std::string& path) {
  static constexpr std::array<const char*, 3> axis{"x", "y", "z"};
  const std::uint32_t n = load_le_u32(bytes.data() + 80);
  StlSoup soup;
  soup.corners.reserve(n);
  soup.origin.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + std::size_t(50) * t;
    std::array<math::Vec3<double>, 3> corners{};
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        const float f = std::bit_cast<float>(load_le_u32(rec + 12 + 12 * c + 4 * k));
        if (!std::isfinite(f)) {
          stl_fail(path, "triangle " + std::to_string(t) + ": the " + axis[k] + " coordinate of vertex " +
                             std::to_string(c + 1) + " is " + format_number(f) + "; expected a finite number");
        }
        corners[c][k] = f;
      }
    }
    soup.corners.push_back(corners);
    soup.origin.push_back(t);
  }
  return soup;
}

/// True when the bytes after optional whitespace (or a UTF-8 byte-order mark) begin with
/// 'solid' and hold no control character other than whitespace: binary records nearly always
/// hold NUL bytes (zero attribute counts, small floats), text never does.
inline bool looks_like_ascii_stl(std::string_view bytes) {
  std::string_view s = bytes;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
  while (!s.empty() && (s.front() == ' ' || (s.front() >= '\t' && s.front() <= '\r'))) s.remove_prefix(1);
  if (!StlTokenizer::keyword_is(s.substr(0, 5), "solid")) return false;
  return std::none_of(s.begin(), s.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u < 0x20 && !(u >= '\t' && u <= '\r');
  });
}

/// Checks mesh indices and coordinates before writing, so that a file is never written that
/// read_stl would refuse.
inline void check_writable(const TriangleMesh& mesh, const std::string& path, bool float32) {
  const auto fail = [&](const std::string& m) {
    throw std::invalid_argument("icedem::geometry::write_stl: '" + path + "': mesh '" + mesh.name + "' " + m);
  };
  if (mesh.triangles.empty()) fail("has no triangles; an STL file needs at least one facet");
  if (float32 && mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
    fail("has more triangles than the uint32 count of binary STL can hold");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const Index v : mesh.triangles[t]) {
      if (v >= mesh.vertices.size()) {
        fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) + " of " +
             std::to_string(mesh.vertices.size()));
      }
      const auto& p = mesh.vertices[v];
      for (int k = 0; k < 3; ++k) {
        const double x = float32 ? double(static_cast<float>(p[k])) : p[k];
        if (!std::isfinite(x)) {
          fail("triangle " + std::to_string(t) + " has a corner " + format_point(p) + " m that is not finite" +
               (float32 ? " in float32" : ""));
        }
      }
    }
  }
}

/// " (<strerror(errno)>)" when errno says why a write failed (No space left on device), else "".
inline std::string write_reason() {
  const int e = errno;
  return e != 0 ? std::string(" (") + std::strerror(e) + ")" : std::string();
}

inline std::ofstream open_for_writing(const std::string& path) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw std::runtime_error("icedem::geometry::write_stl: cannot open '" + path + "' for writing" + write_reason());
  return out;
}

/// Closes `out`, throwing if any write since open_for_writing failed (errno then says why: the
/// writes are not checked one by one).
inline void finish_writing(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw std::runtime_error("icedem::geometry::write_stl: writing '" + path + "' failed" + write_reason());
}

}  // namespace detail

/// Reads an STL file (metres assumed) into an indexed mesh.
///
/// Format detection: a file whose size is 84 + 50 n bytes, n being the uint32 count in bytes
/// 80-83, is binary, unless it also reads as ASCII text beginning with 'solid' (some binary
/// files begin with 'solid' too, which is why the word alone decides nothing); a file of another
/// size is ASCII if it begins with 'solid' and holds no binary bytes, else it is refused as a
/// damaged binary file. Corners are welded (see stl_weld_relative_tolerance); facet normals are
/// ignored, the corner order gives the orientation. ASCII files may hold several solids, which
/// are merged. The mesh is named after 'solid <name>' or, failing that, the file's stem.
///
/// Throws std::runtime_error naming the file and the line (ASCII) or triangle index (binary,
/// counting from 0) for a missing or unreadable file, a truncated binary file, a facet without
/// exactly 3 vertices, a non-numeric or non-finite coordinate, a zero-area triangle (no normal,
/// so no wall contact could use it) and a file without facets.
[[nodiscard]] inline TriangleMesh read_stl(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) detail::stl_fail(path, ec ? "cannot open: " + ec.message() : "cannot open: no such file");
  if (fs::is_directory(path, ec)) detail::stl_fail(path, "cannot open: it is a directory, expected an STL file");
  // A named pipe or a device would block or never end.
  if (!fs::is_regular_file(path, ec)) detail::stl_fail(path, "cannot open: not a regular file, expected an STL file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) detail::stl_fail(path, "cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) detail::stl_fail(path, "cannot determine the file size");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) detail::stl_fail(path, "reading failed");
  const std::string stem = fs::path(path).stem().string();

  const bool ascii_candidate = detail::looks_like_ascii_stl(bytes);
  const std::uint64_t count = bytes.size() >= 84 ? detail::load_le_u32(bytes.data() + 80) : 0;
  const std::uint64_t binary_size = 84 + 50 * count;
  const bool binary_candidate = bytes.size() >= 84 && bytes.size() == binary_size;

  if (ascii_candidate) {
    std::string name;
    if (!binary_candidate) {
      auto soup = detail::parse_stl_ascii(bytes, path, name);
      return detail::weld_stl(soup, name.empty() ? stem : name, path);
    }
    // Text whose size happens to match its bytes 80-83 read as a count: ASCII if it parses.
    try {
      auto soup = detail::parse_stl_ascii(bytes, path, name);
      return detail::weld_stl(soup, name.empty() ? stem : name, path);
    } catch (const std::runtime_error&) {
      // Not ASCII after all: the size says binary, so the binary reading below decides.
    }
  }
  if (!binary_candidate) {
    // Neither format fits; most often a binary file cut short, so say where it was cut.
    std::string why = "it is not ASCII STL (no leading 'solid' followed by text only) and ";
    if (bytes.size() < 84) {
      detail::stl_fail(path, why + "at " + std::to_string(bytes.size()) +
                                 " bytes it is too short for binary STL; expected at least 84 bytes (80-byte header "
                                 "and uint32 triangle count)");
    }
    why += "as binary STL its header announces " + std::to_string(count) + " triangles, i.e. 84 + 50 * " +
           std::to_string(count) + " = " + std::to_string(binary_size) + " bytes, but the file has " +
           std::to_string(bytes.size()) + " bytes";
    if (bytes.size() < binary_size) {
      why += ": truncated in triangle " + std::to_string((bytes.size() - 84) / 50) + " (counting from 0)";
    } else {
      why += ": " + std::to_string(bytes.size() - binary_size) + " extra bytes after the last triangle";
    }
    detail::stl_fail(path, why);
  }
  auto soup = detail::parse_stl_binary(bytes, path);
  return detail::weld_stl(soup, stem, path);
}

/// Writes the mesh as ASCII STL ('solid <name>'), coordinates in m with the shortest decimal
/// text that reads back to the same double, so read_stl returns the same coordinates.
/// Throws std::invalid_argument for an empty mesh, an index out of range or a non-finite
/// coordinate, std::runtime_error when the file cannot be written.
inline void write_stl_ascii(const TriangleMesh& mesh, const std::string& path) {
  detail::check_writable(mesh, path, false);
  auto out = detail::open_for_writing(path);
  std::string name = mesh.name;
  for (char& ch : name) {
    if (ch == '\n' || ch == '\r') ch = ' ';  // the name must stay on the 'solid' line
  }
  out << "solid " << name << '\n';
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto n = triangle_normal(mesh, t);
    out << "  facet normal " << detail::format_number(n.x) << ' ' << detail::format_number(n.y) << ' '
        << detail::format_number(n.z) << "\n    outer loop\n";
    for (const Index v : mesh.triangles[t]) {
      const auto& p = mesh.vertices[v];
      out << "      vertex " << detail::format_number(p.x) << ' ' << detail::format_number(p.y) << ' '
          << detail::format_number(p.z) << '\n';
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << name << '\n';
  detail::finish_writing(out, path);
}

/// Writes the mesh as binary STL (little-endian float32, so coordinates are rounded to float,
/// about 6e-8 relative). The header says 'binary STL written by icedem: <name>' and never
/// begins with 'solid', which naive readers would take for ASCII.
/// Throws as write_stl_ascii, and also for coordinates that overflow float32.
inline void write_stl_binary(const TriangleMesh& mesh, const std::string& path) {
  detail::check_writable(mesh, path, true);
  auto out = detail::open_for_writing(path);
  std::array<char, 84> head{};
  const std::string title = "binary STL written by icedem: " + mesh.name;
  std::memcpy(head.data(), title.data(), std::min<std::size_t>(title.size(), 80));
  detail::store_le_u32(head.data() + 80, static_cast<std::uint32_t>(mesh.triangles.size()));
  out.write(head.data(), head.size());
  std::array<char, 50> rec{};  // bytes 48-49, the attribute byte count, stay 0 as the format asks
  const auto put = [&rec](int slot, const math::Vec3<double>& p) {
    for (int k = 0; k < 3; ++k) {
      detail::store_le_u32(rec.data() + 12 * slot + 4 * k, std::bit_cast<std::uint32_t>(static_cast<float>(p[k])));
    }
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    put(0, triangle_normal(mesh, t));
    for (int c = 0; c < 3; ++c) put(c + 1, mesh.vertices[mesh.triangles[t][c]]);
    out.write(rec.data(), rec.size());
  }
  detail::finish_writing(out, path);
}

}  // namespace icedem::geometry
