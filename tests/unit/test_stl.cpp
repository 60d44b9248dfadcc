// SPDX-License-Identifier: MIT
// STL reading and writing: round trips, format detection, welding and refusal of bad files.
#include "support/doctest_config.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/stat.h>  // mkfifo

#include "icedem/geometry/generators.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/geometry/stl.hpp"

namespace {

namespace fs = std::filesystem;
using icedem::geometry::TriangleMesh;

/// A fresh directory under the system temp dir, removed with everything in it at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("icedem_test_stl_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path / name).string(); }
};

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Binary STL bytes (little-endian host assumed, as on every machine the tests run on) with the
/// given 80-byte header text and triangles of 9 floats each.
std::string binary_stl(const std::string& header, const std::vector<std::array<float, 9>>& tris) {
  static_assert(std::endian::native == std::endian::little);
  std::string b(84, '\0');
  std::memcpy(b.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  const auto n = static_cast<std::uint32_t>(tris.size());
  std::memcpy(b.data() + 80, &n, 4);
  for (const auto& t : tris) {
    std::string rec(50, '\0');  // zero normal and attribute
    std::memcpy(rec.data() + 12, t.data(), 36);
    b += rec;
  }
  return b;
}

/// Unit tetrahedron with outward corner order; volume 1/6 m^3.
const std::vector<std::array<float, 9>> tetra = {
    {0, 0, 0, 0, 1, 0, 1, 0, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 1}, {0, 0, 0, 0, 0, 1, 0, 1, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};

/// Message of the std::runtime_error read_stl throws for path, or "" when it reads fine.
std::string read_error(const std::string& path) {
  try {
    (void)icedem::geometry::read_stl(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

bool has(const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; }

/// Unit cube [0,1]^3 as hand-written ASCII STL, 12 facets counter-clockwise seen from outside.
/// Facet normals are deliberately sloppy (all 0 0 0): read_stl orients by corner order.
/// x_once replaces the x of corner (1, 1, 1) in its first facet only, to test welding.
std::string cube_ascii(double x_once = 1.0) {
  std::ostringstream e;
  e.precision(17);
  e << x_once;
  const auto f = [](const std::string& a, const std::string& b, const std::string& c) {
    return "  facet normal 0 0 0\n    outer loop\n      vertex " + a + "\n      vertex " + b + "\n      vertex " + c +
           "\n    endloop\n  endfacet\n";
  };
  const std::string p000 = "0 0 0", p100 = "1 0 0", p010 = "0 1 0", p110 = "1 1 0", p001 = "0 0 1", p101 = "1 0 1",
                    p011 = "0 1 1", p111 = "1 1 1", p111_once = e.str() + " 1 1";
  return "solid cube\n" + f(p000, p010, p110) + f(p000, p110, p100) +  // z = 0, normal -z
         f(p001, p101, p111_once) + f(p001, p111, p011) +              // z = 1, normal +z
         f(p000, p100, p101) + f(p000, p101, p001) +                   // y = 0, normal -y
         f(p010, p011, p111) + f(p010, p111, p110) +                   // y = 1, normal +y
         f(p000, p001, p011) + f(p000, p011, p010) +                   // x = 0, normal -x
         f(p100, p110, p111) + f(p100, p111, p101) +                   // x = 1, normal +x
         "endsolid cube\n";
}

}  // namespace

TEST_CASE("an ice cone written as ASCII and as binary STL reads back equal") {
  const TempDir dir;
  icedem::geometry::IceConeParams params{};
  params.n_segments = 24;
  const TriangleMesh orig = icedem::geometry::ice_cone(params);
  const std::string ascii = dir.file("cone_ascii.stl"), binary = dir.file("cone_binary.stl");
  icedem::geometry::write_stl_ascii(orig, ascii);
  icedem::geometry::write_stl_binary(orig, binary);
  // Binary size is fixed by the format: 84 + 50 bytes per triangle.
  CHECK(fs::file_size(binary) == 84 + 50 * orig.triangles.size());

  const TriangleMesh a = icedem::geometry::read_stl(ascii);
  const TriangleMesh b = icedem::geometry::read_stl(binary);
  CHECK(a.name == "ice_cone");     // from 'solid ice_cone'
  CHECK(b.name == "cone_binary");  // binary has no name field: the file stem
  for (const TriangleMesh* m : {&a, &b}) {
    // Welding restores the shared vertices: same counts as the generator's indexed mesh.
    CHECK(m->vertices.size() == orig.vertices.size());
    REQUIRE(m->triangles.size() == orig.triangles.size());
    CHECK(icedem::geometry::is_closed(*m));
  }
  bool ascii_exact = true, binary_is_float = true;
  for (std::size_t t = 0; t < orig.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const auto& p = orig.vertices[orig.triangles[t][c]];
      const auto& pa = a.vertices[a.triangles[t][c]];
      const auto& pb = b.vertices[b.triangles[t][c]];
      for (int k = 0; k < 3; ++k) {
        // ASCII uses the shortest round-trip decimal form: bit-identical doubles.
        ascii_exact = ascii_exact && pa[k] == p[k];
        // Binary stores float32: the value read is exactly the float nearest to the original.
        binary_is_float = binary_is_float && pb[k] == double(static_cast<float>(p[k]));
      }
    }
  }
  CHECK(ascii_exact);
  CHECK(binary_is_float);
  // Float rounding (6e-8 relative per coordinate) moves the volume by far less than 1e-6.
  const double v = icedem::geometry::signed_volume(orig);
  CHECK(icedem::geometry::signed_volume(a) == doctest::Approx(v).epsilon(1e-12));
  CHECK(icedem::geometry::signed_volume(b) == doctest::Approx(v).epsilon(1e-6));
}

TEST_CASE("a hand-written ASCII cube welds to 8 vertices and a closed unit solid") {
  const TempDir dir;
  const std::string path = dir.file("cube.stl");
  write_bytes(path, cube_ascii());
  const auto m = icedem::geometry::read_stl(path);
  CHECK(m.name == "cube");
  CHECK(m.vertices.size() == 8);
  CHECK(m.triangles.size() == 12);
  CHECK(icedem::geometry::is_closed(m));
  // Unit cube: volume 1 m^3 and centroid (0.5, 0.5, 0.5) m, exact in binary floating point.
  CHECK(icedem::geometry::signed_volume(m) == doctest::Approx(1.0).epsilon(1e-15).scale(0));
  const auto c = icedem::geometry::centroid(m);
  CHECK(c.x == doctest::Approx(0.5).epsilon(1e-15).scale(0));
  CHECK(c.y == doctest::Approx(0.5).epsilon(1e-15).scale(0));
  CHECK(c.z == doctest::Approx(0.5).epsilon(1e-15).scale(0));

  // Welding tolerance is 1e-9 of the diagonal (sqrt 3 m): a corner off by 1e-12 m still welds,
  // one off by 1e-6 m becomes a ninth vertex and opens the surface.
  write_bytes(path, cube_ascii(1.0 + 1e-12));
  CHECK(icedem::geometry::read_stl(path).vertices.size() == 8);
  write_bytes(path, cube_ascii(1.0 + 1e-6));
  const auto split = icedem::geometry::read_stl(path);
  CHECK(split.vertices.size() == 9);
  CHECK_FALSE(icedem::geometry::is_closed(split));
}

TEST_CASE("corners scattered within the weld tolerance weld, wherever the grid cells fall") {
  const TempDir dir;
  const std::string path = dir.file("jitter.stl");
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    // A random box size puts the far corners anywhere within a weld-grid cell, so over 40
    // trials copies of one corner fall on both sides of cell faces.
    const icedem::math::Vec3<double> hi{1.0 + unit(rng), 1.0 + unit(rng), 1.0 + unit(rng)};
    const auto box = icedem::geometry::box_walls({0.0, 0.0, 0.0}, hi, true);
    // Tolerance = 1e-9 * diagonal. Each of the 36 listed corners moves by up to 0.2 tol per
    // axis, so two copies of a corner lie within 0.4 sqrt(3) tol = 0.69 tol: all must weld.
    const double tol = 1e-9 * icedem::math::norm(hi);
    TriangleMesh soup;
    soup.name = "jitter";
    for (const auto& tri : box.triangles) {
      const auto first = static_cast<icedem::Index>(soup.vertices.size());
      for (const auto v : tri) {
        auto p = box.vertices[v];
        for (int k = 0; k < 3; ++k) p[k] += (unit(rng) - 0.5) * 0.4 * tol;
        soup.vertices.push_back(p);
      }
      soup.triangles.push_back({first, first + 1, first + 2});
    }
    icedem::geometry::write_stl_ascii(soup, path);
    const auto m = icedem::geometry::read_stl(path);
    CHECK(m.vertices.size() == 8);
    CHECK(icedem::geometry::is_closed(m));
  }
}

TEST_CASE("a binary STL whose header begins with 'solid' is read as binary") {
  const TempDir dir;
  const std::string path = dir.file("tetra_solid_header.stl");
  write_bytes(path, binary_stl("solid tetra exported by a tool that writes 'solid' into binary headers", tetra));
  const auto m = icedem::geometry::read_stl(path);
  CHECK(m.vertices.size() == 4);
  CHECK(m.triangles.size() == 4);
  CHECK(icedem::geometry::is_closed(m));
  // Unit right tetrahedron: 1/6 m^3 (coordinates 0 and 1 are exact in float32).
  CHECK(icedem::geometry::signed_volume(m) == doctest::Approx(1.0 / 6.0).epsilon(1e-15).scale(0));
}

TEST_CASE("malformed STL files are refused naming the file and the line or triangle") {
  const TempDir dir;
  const auto ascii_file = [&](const std::string& name, const std::string& text) {
    const std::string path = dir.file(name);
    write_bytes(path, text);
    return path;
  };
  const std::string head = "solid bad\n  facet normal 0 0 1\n    outer loop\n";  // lines 1-3
  const std::string tail = "    endloop\n  endfacet\nendsolid bad\n";

  SUBCASE("missing file") {
    const std::string path = dir.file("does_not_exist.stl");
    const auto msg = read_error(path);
    CHECK(has(msg, path));
    CHECK(has(msg, "no such file"));
  }
  SUBCASE("not a regular file") {
    // A named pipe would block the reader forever, a device never end.
    const std::string fifo = dir.file("pipe.stl");
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    CHECK(has(read_error(fifo), "not a regular file"));
    CHECK(has(read_error("/dev/zero"), "not a regular file"));
  }
  SUBCASE("truncated binary") {
    // 480 triangles written, cut inside triangle 5: 84 + 5 * 50 + 20 bytes remain.
    auto cone = icedem::geometry::ice_cone({});
    const std::string path = dir.file("truncated.stl");
    icedem::geometry::write_stl_binary(cone, path);
    write_bytes(path, read_bytes(path).substr(0, 84 + 5 * 50 + 20));
    const auto msg = read_error(path);
    CHECK(has(msg, "truncated.stl"));
    CHECK(has(msg, "truncated in triangle 5"));
    CHECK(has(msg, std::to_string(84 + 50 * cone.triangles.size()) + " bytes"));  // the size it expected
  }
  SUBCASE("truncated binary whose header begins with 'solid'") {
    const std::string path = dir.file("truncated_solid.stl");
    write_bytes(path, binary_stl("solid x", tetra).substr(0, 84 + 2 * 50 + 7));
    CHECK(has(read_error(path), "truncated in triangle 2"));
  }
  SUBCASE("too short to be anything") {
    const auto msg = read_error(ascii_file("tiny.stl", "hello"));
    CHECK(has(msg, "tiny.stl"));
    CHECK(has(msg, "at least 84 bytes"));
  }
  SUBCASE("facet with two vertices") {
    const auto msg = read_error(ascii_file("two.stl", head + "      vertex 0 0 0\n      vertex 1 0 0\n" + tail));
    CHECK(has(msg, "two.stl"));
    CHECK(has(msg, "line 6"));  // the 'endloop' that came too early
    CHECK(has(msg, "has 2 vertex line(s)"));
    CHECK(has(msg, "expected exactly 3"));
  }
  SUBCASE("facet with four vertices") {
    const auto msg =
        read_error(ascii_file("four.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n" + tail));
    CHECK(has(msg, "line 7"));
    CHECK(has(msg, "4th 'vertex'"));
  }
  SUBCASE("non-numeric coordinate") {
    const auto msg = read_error(ascii_file("word.stl", head + "vertex 0 0 0\nvertex 1 0 abc\nvertex 0 1 0\n" + tail));
    CHECK(has(msg, "word.stl"));
    CHECK(has(msg, "line 5"));
    CHECK(has(msg, "expected a number for the z coordinate of vertex 2, found 'abc'"));
  }
  SUBCASE("NaN coordinate in ASCII") {
    const auto msg = read_error(ascii_file("nan.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\n" + tail));
    CHECK(has(msg, "line 6"));
    CHECK(has(msg, "expected a finite number"));
  }
  SUBCASE("infinite coordinate in binary") {
    auto tris = tetra;
    tris[1][4] = std::numeric_limits<float>::infinity();  // triangle 1, vertex 2, y
    const std::string path = dir.file("inf.stl");
    write_bytes(path, binary_stl("icedem test", tris));
    const auto msg = read_error(path);
    CHECK(has(msg, "inf.stl"));
    CHECK(has(msg, "triangle 1: the y coordinate of vertex 2 is inf; expected a finite number"));
  }
  SUBCASE("huge coordinate in ASCII: refused by size, not as a zero-area triangle") {
    // (1e300)^2 overflows: the area test would see inf / inf and call the triangle degenerate.
    const auto msg =
        read_error(ascii_file("huge.stl", head + "vertex 0 0 0\nvertex 1e300 0 0\nvertex 0 1e300 0\n" + tail));
    CHECK(has(msg, "huge.stl"));
    CHECK(has(msg, "line 2 (facet 0)"));
    CHECK(has(msg, "the x coordinate of vertex 2 is 1e+300 m"));
    CHECK(has(msg, "allowed range [-1e+07, 1e+07] m"));
    CHECK(!has(msg, "zero area"));
  }
  SUBCASE("huge coordinate in binary") {
    auto tris = tetra;
    tris[2][8] = -3e8f;  // triangle 2, vertex 3, z: 300 000 km
    const std::string path = dir.file("huge_binary.stl");
    write_bytes(path, binary_stl("icedem test", tris));
    const auto msg = read_error(path);
    CHECK(has(msg, "huge_binary.stl"));
    CHECK(has(msg, "triangle 2: the z coordinate of vertex 3 is -3e+08 m"));
  }
  SUBCASE("coordinates at the limit are read") {
    const std::string path = ascii_file("large.stl", head + "vertex 0 0 0\nvertex 1e7 0 0\nvertex 0 -1e7 0\n" + tail);
    CHECK(icedem::geometry::read_stl(path).triangles.size() == 1);
  }
  SUBCASE("zero-area triangle") {
    const auto msg = read_error(ascii_file("flat.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n" + tail));
    CHECK(has(msg, "flat.stl"));
    CHECK(has(msg, "line 2 (facet 0)"));  // the line of its 'facet' keyword
    CHECK(has(msg, "zero area"));
  }
  SUBCASE("zero-area triangle in binary") {
    auto tris = tetra;
    tris.push_back({0, 0, 0, 0, 0, 0, 1, 1, 1});  // two corners coincide
    const std::string path = dir.file("flat_binary.stl");
    write_bytes(path, binary_stl("icedem test", tris));
    CHECK(has(read_error(path), "triangle 4: triangle (0, 0, 0), (0, 0, 0), (1, 1, 1) m has zero area"));
  }
  SUBCASE("empty ASCII solid") {
    const auto msg = read_error(ascii_file("empty.stl", "solid empty\nendsolid empty\n"));
    CHECK(has(msg, "empty.stl"));
    CHECK(has(msg, "no facets"));
  }
  SUBCASE("empty binary") {
    const std::string path = dir.file("empty_binary.stl");
    write_bytes(path, binary_stl("icedem test", {}));
    CHECK(has(read_error(path), "0 triangles"));
  }
  SUBCASE("ASCII cut off before endsolid") {
    const auto msg =
        read_error(ascii_file("cut.stl", head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n    endloop\n"));
    CHECK(has(msg, "expected 'endfacet' after 'endloop', found end of file"));
  }
  SUBCASE("writers refuse an empty mesh") {
    CHECK_THROWS_WITH_AS(icedem::geometry::write_stl_ascii(TriangleMesh{}, dir.file("w.stl")),
                         doctest::Contains("no triangles"), std::invalid_argument);
    CHECK_THROWS_AS(icedem::geometry::write_stl_binary(TriangleMesh{}, dir.file("w.stl")), std::invalid_argument);
  }
#ifdef __linux__
  SUBCASE("a write that fails names the file and the reason") {
    // Found by tools/hostile-inputs.sh: the ship's hull.stl on a full disk said only "failed".
    if (std::filesystem::exists("/dev/full")) {
      TriangleMesh box;
      box.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      box.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
      CHECK_THROWS_WITH_AS(icedem::geometry::write_stl_ascii(box, "/dev/full"),
                           "icedem::geometry::write_stl: writing '/dev/full' failed (No space left on device)",
                           std::runtime_error);
    }
  }
#endif
}
