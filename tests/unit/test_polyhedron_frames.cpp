// SPDX-License-Identifier: MIT
// VTK frames of dilated polyhedra (io::FrameWriter): each element's core faces as polygons in the
// world frame, its dilation r a cell field, the walls their triangles; the file parsed back and
// measured against the known cores.
#include "support/doctest_config.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "icedem/backends/serial.hpp"
#include "icedem/bonds/no_bond.hpp"
#include "icedem/contact/linear_spring_dashpot.hpp"
#include "icedem/engine/policies.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/geometry/convex_core.hpp"
#include "icedem/geometry/core_table.hpp"
#include "icedem/geometry/generators.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/io/frames.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"

namespace {

using namespace icedem;
using V3 = math::Vec3<double>;
using Poly = shapes::DilatedPolyhedron<double>;
using Config = Policies<Poly, contact::LinearSpringDashpot<double>, bonds::NoBond<double>, integrators::RigidBodyVerlet,
                        backends::Serial>;

/// The axis-aligned box core of half extents h (m) centred at the origin.
geometry::ConvexCore box_core(const V3& h) {
  std::vector<V3> p;
  for (int k = 0; k < 8; ++k) p.push_back(V3{k & 1 ? h.x : -h.x, k & 2 ? h.y : -h.y, k & 4 ? h.z : -h.z});
  return geometry::convex_hull(p);
}

/// A VTK XML file read back: its Piece's counts and each DataArray's numbers by name (the
/// Points' array under "Points"), after checking that every element closes in order.
struct VtkFile {
  std::map<std::string, std::size_t> counts;  ///< NumberOfPoints, NumberOfPolys, ...
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, int> components;
};

VtkFile read_vtk(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string text = bytes.str();
  VtkFile out;
  // Tags balance: every <X ...> is closed by </X> in order, or is self-closing.
  std::vector<std::string> open;
  const std::regex tag(R"(<(/?)([A-Za-z]+)([^>]*?)(/?)>)");
  std::string section;  // the enclosing element of the current DataArray
  for (auto it = std::sregex_iterator(text.begin(), text.end(), tag); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    const std::string name = m[2];
    if (m[1] == "/") {
      REQUIRE(!open.empty());
      CHECK(open.back() == name);
      open.pop_back();
      continue;
    }
    if (m[4] == "/") continue;
    open.push_back(name);
    const std::string attrs = m[3];
    if (name == "Piece") {
      const std::regex count(R"re((\w+)="(\d+)")re");
      for (auto c = std::sregex_iterator(attrs.begin(), attrs.end(), count); c != std::sregex_iterator(); ++c)
        out.counts[(*c)[1]] = std::stoul((*c)[2]);
    }
    if (name == "Points") section = "Points";
    if (name == "DataArray") {
      std::smatch a;
      std::string array = section;
      if (std::regex_search(attrs, a, std::regex(R"re(Name="([^"]*)")re"))) array = a[1];
      REQUIRE(std::regex_search(attrs, a, std::regex(R"re(NumberOfComponents="(\d+)")re")));
      out.components[array] = std::stoi(a[1]);
      CHECK(attrs.find("format=\"ascii\"") != std::string::npos);
      const auto begin = std::size_t(m.position(0) + m.length(0));
      const auto end = text.find("</DataArray>", begin);
      std::istringstream values(text.substr(begin, end - begin));
      double v;
      while (values >> v) out.arrays[array].push_back(v);
    }
  }
  CHECK(open.empty());
  return out;
}

/// Area of polygon k (Newell's normal, half its length), m^2.
double polygon_area(const VtkFile& f, std::size_t k) {
  const auto& pts = f.arrays.at("Points");
  const auto& con = f.arrays.at("connectivity");
  const auto& off = f.arrays.at("offsets");
  const auto b = k == 0 ? std::size_t(0) : std::size_t(off[k - 1]), e = std::size_t(off[k]);
  V3 n{};
  for (std::size_t c = b; c < e; ++c) {
    const auto i = std::size_t(con[c]), j = std::size_t(con[c + 1 < e ? c + 1 : b]);
    const V3 p{pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]}, q{pts[3 * j], pts[3 * j + 1], pts[3 * j + 2]};
    n += math::cross(p, q);
  }
  return 0.5 * math::norm(n);
}

}  // namespace

TEST_CASE("polyhedron frames: two known boxes are their cores' faces, with their areas, and the file parses") {
  // Two boxes of full extents 1 x 0.6 x 0.4 m and 0.4 x 0.4 x 0.2 m, dilated by 0.05 and 0.02 m,
  // the second turned 30 deg about (1, 2, 3) and moving; a floor of 2 triangles.
  const V3 h1{0.5, 0.3, 0.2}, h2{0.2, 0.2, 0.1};
  const double r1 = 0.05, r2 = 0.02;
  const double area1 = 8 * (h1.x * h1.y + h1.y * h1.z + h1.z * h1.x);  // 2.48 m^2
  const double area2 = 8 * (h2.x * h2.y + h2.y * h2.z + h2.z * h2.x);  // 0.48 m^2
  Settings<double> s;
  s.gravity = {};
  Simulation<Config> sim(s);
  contact::Material ice;
  ice.name = "ice";
  ice.density = 900;
  ice.linear_stiffness = 1e5;
  const unsigned m = sim.add_material(ice);
  Poly::Table table;
  const auto f1 = geometry::frame_core(box_core(h1), r1), f2 = geometry::frame_core(box_core(h2), r2);
  const auto row1 = table.add(f1), row2 = table.add(f2);
  sim.set_shape_table(std::move(table));
  const auto turn = math::from_rotation_vector(V3{1, 2, 3} * (math::pi<double> / 6 / std::sqrt(14.0)));
  sim.add_element(V3{0, 0, 1} + f1.position, row1, m, {}, {}, f1.orientation);
  sim.add_element(V3{3, 0, 1} + math::rotate(turn, f2.position), row2, m, {0.5, -0.25, 0}, {0, 0, 0.1},
                  turn * f2.orientation);
  sim.add_wall(geometry::rectangle_plane({0, 0, 0}, {0, 0, 1}, 10.0, 10.0), m);
  sim.initialize();
  const auto dir = std::filesystem::temp_directory_path() / "icedem_polyhedron_frames";
  std::filesystem::remove_all(dir);
  io::FrameWriter writer(dir);
  writer.write(sim);
  REQUIRE(std::filesystem::exists(dir / "frame_000000_floes.vtp"));
  CHECK(std::filesystem::exists(dir / "floes.pvd"));
  CHECK(std::filesystem::exists(dir / "wall0.pvd"));
  CHECK(!std::filesystem::exists(dir / "frame_000000.vtu"));  // no sphere points for polyhedra
  const auto f = read_vtk(dir / "frame_000000_floes.vtp");
  // Counts: 8 + 8 vertices, 6 + 6 quadrilateral faces; each array as long as its header says.
  CHECK(f.counts.at("NumberOfPoints") == 16);
  CHECK(f.counts.at("NumberOfPolys") == 12);
  CHECK(f.counts.at("NumberOfVerts") == 0);
  CHECK(f.arrays.at("Points").size() == 3 * f.counts.at("NumberOfPoints"));
  REQUIRE(f.arrays.at("offsets").size() == f.counts.at("NumberOfPolys"));
  CHECK(f.arrays.at("connectivity").size() == std::size_t(f.arrays.at("offsets").back()));
  CHECK(f.arrays.at("connectivity").size() == 12 * 4);
  for (const char* name : {"id", "velocity", "force", "spin", "dilation"})
    CHECK(f.arrays.at(name).size() == f.counts.at("NumberOfPolys") * std::size_t(f.components.at(name)));
  // Areas: each element's polygons sum to its core's surface (1e-12 relative); ids and r per face.
  double sum1 = 0, sum2 = 0;
  for (std::size_t k = 0; k < 12; ++k) {
    const bool first = f.arrays.at("id")[k] == 0;
    (first ? sum1 : sum2) += polygon_area(f, k);
    CHECK(f.arrays.at("dilation")[k] == (first ? r1 : r2));
    CHECK(f.arrays.at("id")[k] == (k < 6 ? 0 : 1));
  }
  CAPTURE(sum1);
  CAPTURE(sum2);
  CHECK(std::abs(sum1 / area1 - 1) < 1e-12);
  CHECK(std::abs(sum2 / area2 - 1) < 1e-12);
  // The turned box's vertices lie where the turn takes the box's corners (its centroid at (3, 0, 1)).
  const auto& pts = f.arrays.at("Points");
  for (int k = 0; k < 8; ++k) {
    const V3 p{pts[3 * (8 + k)] - 3, pts[3 * (8 + k) + 1], pts[3 * (8 + k) + 2] - 1};
    const V3 b = math::rotate(math::Quat<double>{turn.w, -turn.x, -turn.y, -turn.z}, p);
    CHECK(std::abs(std::abs(b.x) - h2.x) < 1e-12);
    CHECK(std::abs(std::abs(b.y) - h2.y) < 1e-12);
    CHECK(std::abs(std::abs(b.z) - h2.z) < 1e-12);
  }
  // Velocity per face: the second box's.
  CHECK(f.arrays.at("velocity")[3 * 6] == 0.5);
  CHECK(f.arrays.at("velocity")[3 * 6 + 1] == -0.25);
  // The floor: its 2 triangles, 3 points each.
  const auto w = read_vtk(dir / "frame_000000_wall0.vtp");
  CHECK(w.counts.at("NumberOfPolys") == 2);
  CHECK(w.counts.at("NumberOfPoints") == 6);
  CHECK(w.arrays.at("connectivity").size() == 6);
  double floor = 0;
  for (std::size_t k = 0; k < 2; ++k) floor += polygon_area(w, k);
  CHECK(std::abs(floor / 100 - 1) < 1e-12);
  std::filesystem::remove_all(dir);
}
