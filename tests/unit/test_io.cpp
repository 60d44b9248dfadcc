// SPDX-License-Identifier: MIT
// Host output: CSV bit-exact round trip, well-formed VTK/PVD files, progress lines, gnuplot scripts, and failed
// writes (a full disk, a folder that is a file) reported as errors naming the file.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "icedem/io/archive.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/io/progress.hpp"
#include "icedem/io/vtk.hpp"
#include "icedem/probes/progress.hpp"
#include "support/doctest_config.hpp"

namespace io = icedem::io;
using V3 = icedem::math::Vec3<double>;

namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "icedem_test_io" / name;
  std::filesystem::remove_all(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// One XML element of a minimal parse: its tag, attributes, enclosing tags and the text it holds.
struct XmlElement {
  std::string tag;
  std::map<std::string, std::string> attrs;
  std::string parent;  // tag of the enclosing element
  std::string text;    // character data up to the first child or the closing tag
};

/// Parses the subset of XML the writers emit (declaration, elements, attributes, text); throws on
/// mismatched or unclosed tags, which is what "well-formed" means for these files.
std::vector<XmlElement> parse_xml(const std::string& s) {
  std::vector<XmlElement> out;
  std::vector<std::size_t> open;  // indices into out
  std::size_t i = 0;
  while ((i = s.find('<', i)) != std::string::npos) {
    if (s.compare(i, 2, "<?") == 0) {
      i = s.find("?>", i) + 2;
      continue;
    }
    const auto end = s.find('>', i);
    if (end == std::string::npos) throw std::runtime_error("unterminated tag");
    std::string body = s.substr(i + 1, end - i - 1);
    i = end + 1;
    if (body[0] == '/') {
      if (open.empty() || out[open.back()].tag != body.substr(1))
        throw std::runtime_error("mismatched </" + body + ">");
      open.pop_back();
      continue;
    }
    const bool self_closing = body.back() == '/';
    if (self_closing) body.pop_back();
    XmlElement e;
    std::size_t k = body.find_first_of(" \n");
    e.tag = body.substr(0, k);
    while (k != std::string::npos && (k = body.find_first_not_of(" \n", k)) != std::string::npos) {
      const auto eq = body.find('=', k);
      const auto q1 = body.find('"', eq);
      const auto q2 = body.find('"', q1 + 1);
      if (eq == std::string::npos || q1 != eq + 1 || q2 == std::string::npos) throw std::runtime_error("bad attribute");
      e.attrs[body.substr(k, eq - k)] = body.substr(q1 + 1, q2 - q1 - 1);
      k = q2 + 1;
    }
    e.parent = open.empty() ? "" : out[open.back()].tag;
    if (!self_closing) e.text = s.substr(i, s.find('<', i) - i);
    out.push_back(e);
    if (!self_closing) open.push_back(out.size() - 1);
  }
  if (!open.empty()) throw std::runtime_error("unclosed <" + out[open.back()].tag + ">");
  return out;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> v;
  std::istringstream ss(text);
  for (double x; ss >> x;) v.push_back(x);
  return v;
}

const XmlElement& find(const std::vector<XmlElement>& xml, const std::string& tag, const std::string& name = "") {
  for (const auto& e : xml)
    if (e.tag == tag && (name.empty() || (e.attrs.count("Name") && e.attrs.at("Name") == name))) return e;
  throw std::runtime_error("no <" + tag + "> named " + name);
}

/// Decodes a base64 string (no padding errors expected: the writer made it).
std::vector<unsigned char> base64_decode(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  std::uint32_t acc = 0;
  int n = 0;
  for (char c : s) {
    const int v = value(c);
    if (v < 0) continue;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    if (++n == 4) {
      out.push_back(static_cast<unsigned char>(acc >> 16));
      out.push_back(static_cast<unsigned char>(acc >> 8));
      out.push_back(static_cast<unsigned char>(acc));
      acc = 0;
      n = 0;
    }
  }
  if (n == 3) {
    out.push_back(static_cast<unsigned char>(acc >> 10));
    out.push_back(static_cast<unsigned char>(acc >> 2));
  } else if (n == 2) {
    out.push_back(static_cast<unsigned char>(acc >> 4));
  }
  return out;
}

/// Sends std::cerr to a string while alive (plot warnings are expected in some tests).
struct CaptureCerr {
  std::ostringstream text;
  std::streambuf* old = std::cerr.rdbuf(text.rdbuf());
  ~CaptureCerr() { std::cerr.rdbuf(old); }
};

}  // namespace

TEST_CASE("CSV round trip is exact to the last bit") {
  const auto dir = temp_dir("csv");
  const auto path = dir / "nested" / "loads.csv";  // parent folders are created
  std::vector<std::vector<double>> rows = {
      {0.1, 1.0 / 3.0, 3.141592653589793},
      {-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max()},
      {std::numeric_limits<double>::min(), -1e-300, 123456789012345680.0},
      {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 0.30000000000000004},
  };
  std::mt19937_64 rng(2024);
  for (int r = 0; r < 200; ++r) {
    std::vector<double> row;
    while (row.size() < 3) {
      const double x = std::bit_cast<double>(rng());  // any bit pattern, all exponents
      if (std::isfinite(x)) row.push_back(x);
    }
    rows.push_back(row);
  }
  {
    io::CsvWriter csv(path, {"t", "Fx", "Fy"});
    csv.row({0.1, 1.0 / 3.0, 3.141592653589793});
    for (std::size_t r = 1; r < rows.size(); ++r) csv.row(rows[r]);
    csv.row({1.0, std::numeric_limits<double>::quiet_NaN(), 2.0});
    CHECK(csv.rows() == rows.size() + 1);
    CHECK_THROWS_WITH_AS(csv.row({1.0, 2.0}), doctest::Contains("row has 2 values, header has 3 columns"),
                         std::invalid_argument);
    CHECK_THROWS_AS(csv.row(std::vector<double>{1.0, 2.0, 3.0, 4.0}), std::invalid_argument);
  }
  CHECK(slurp(path).rfind("t,Fx,Fy\n0.1,0.3333333333333333,3.141592653589793\n-0,5e-324,", 0) == 0);

  const auto table = io::read_csv(path);
  CHECK(table.header == std::vector<std::string>{"t", "Fx", "Fy"});
  REQUIRE(table.rows() == rows.size() + 1);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < 3; ++c) CHECK(bits(table.columns[c][r]) == bits(rows[r][c]));
  CHECK(std::isnan(table.column("Fx").back()));
  CHECK(table.column("Fy").back() == 2.0);
  CHECK(table.index_of("Fy") == 2u);
  CHECK_THROWS_AS((void)table.column("Fz"), std::out_of_range);
}

TEST_CASE("CSV writer validates columns, flushes rows as documented, reader refuses bad rows") {
  const auto dir = temp_dir("csv_checks");
  CHECK_THROWS_AS(io::CsvWriter(dir / "a.csv", {}), std::invalid_argument);
  CHECK_THROWS_AS(io::CsvWriter(dir / "a.csv", {"t", "F,x"}), std::invalid_argument);
  CHECK_THROWS_AS(io::CsvWriter(dir / "a.csv", {"t", "t"}), std::invalid_argument);

  {
    io::CsvWriter csv(dir / "flush.csv", {"t", "F"}, 0.0);  // flush every row
    csv.row({0.5, 2.0});
    CHECK(slurp(dir / "flush.csv") == "t,F\n0.5,2\n");  // on disk while the writer is open
  }
  {
    io::CsvWriter csv(dir / "buffered.csv", {"t", "F"}, 3600.0);
    CHECK(slurp(dir / "buffered.csv") == "t,F\n");  // the header is flushed at once
    csv.row({1.0, 2.0});
    csv.flush();
    CHECK(slurp(dir / "buffered.csv") == "t,F\n1,2\n");
  }

  std::ofstream(dir / "ragged.csv") << "t,F\n1,2\n3\n";
  CHECK_THROWS_WITH_AS(io::read_csv(dir / "ragged.csv"),
                       ((dir / "ragged.csv").string() + ":3: 1 cells, header has 2").insert(0, "read_csv ").c_str(),
                       std::runtime_error);
  std::ofstream(dir / "text.csv") << "t,F\n1,abc\n";
  CHECK_THROWS_AS(io::read_csv(dir / "text.csv"), std::runtime_error);
  CHECK_THROWS_AS(io::read_csv(dir / "missing.csv"), std::runtime_error);
}

TEST_CASE("a failed write is an error naming the file: full disk, a folder that is a file, whole files or none") {
  const auto dir = temp_dir("write_failures");
  std::filesystem::create_directories(dir);
  // A regular file where a folder should be: nothing can be made under it (ENOTDIR).
  const auto blocker = dir / "not_a_folder";
  std::ofstream(blocker) << "x";
  CHECK_THROWS_WITH_AS(io::CsvWriter(blocker / "loads.csv", {"t", "F"}), doctest::Contains("not_a_folder"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(io::write_text_file(blocker / "summary.txt", "text\n"), doctest::Contains("not_a_folder"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(io::CsvWriter::write_file(blocker / "summary.csv", {"a"}, {{1.0}}),
                       doctest::Contains("not_a_folder"), std::runtime_error);
  CHECK_THROWS_WITH_AS(io::write_points_vtu(blocker / "frame.vtu", {V3{0, 0, 0}}), doctest::Contains("not_a_folder"),
                       std::runtime_error);

#ifdef __linux__
  // /dev/full takes the open and fails every write with ENOSPC when the buffer reaches it: a full disk. The header
  // is flushed at once, so the writer refuses in its constructor; a writer that got past it refuses at its flush.
  if (std::filesystem::exists("/dev/full")) {
    CHECK_THROWS_WITH_AS(io::CsvWriter("/dev/full", {"t", "F"}), doctest::Contains("/dev/full"), std::runtime_error);
    CHECK_THROWS_WITH_AS(io::CsvWriter("/dev/full", {"t", "F"}), doctest::Contains("No space left on device"),
                         std::runtime_error);
    std::ofstream full("/dev/full");
    full << "summary";
    full.flush();
    CHECK_FALSE(full.good());  // the stream state the writers check after flush
    // A whole file larger than the stream's buffer fails inside its body, before the flush: the
    // reason is named all the same (found by tools/hostile-inputs.sh: a VTK frame on a full
    // disk said only "failed").
    std::filesystem::create_symlink("/dev/full", dir / "frame.vtu.tmp");
    CHECK_THROWS_WITH_AS(io::write_text_file(dir / "frame.vtu", std::string(1 << 20, 'x')),
                         doctest::Contains("frame.vtu failed (No space left on device)"), std::runtime_error);
    CHECK_FALSE(std::filesystem::is_symlink(dir / "frame.vtu.tmp"));
    CHECK_FALSE(std::filesystem::exists(dir / "frame.vtu"));
  }
#endif

  // Whole or not at all: a body that fails leaves the earlier file as it was and no temporary behind.
  const auto summary = dir / "summary.txt";
  io::write_text_file(summary, "first\n");
  CHECK(slurp(summary) == "first\n");
  CHECK_THROWS_AS(io::write_file_atomically(summary,
                                            [](std::ostream& os) {
                                              os << "half";
                                              throw std::runtime_error("body failed");
                                            }),
                  std::runtime_error);
  CHECK(slurp(summary) == "first\n");
  CHECK_FALSE(std::filesystem::exists(dir / "summary.txt.tmp"));
  // A folder where the file should go: the rename fails, the message names both.
  std::filesystem::create_directories(dir / "taken" / "inner");
  CHECK_THROWS_WITH_AS(io::write_text_file(dir / "taken", "x"), doctest::Contains("taken"), std::runtime_error);
  CHECK_FALSE(std::filesystem::exists(dir / "taken.tmp"));
  io::CsvWriter::write_file(dir / "summary.csv", {"a", "b"}, {{1.0, 2.0}, {3.0, 4.5}});
  CHECK(slurp(dir / "summary.csv") == "a,b\n1,2\n3,4.5\n");
  CHECK_FALSE(std::filesystem::exists(dir / "summary.csv.tmp"));
}

TEST_CASE("a checkpoint archive that cannot be written names the file and the reason, and leaves the old one") {
  // Found by tools/hostile-inputs.sh: a full disk at a checkpoint said "writing
  // checkpoint.bin.tmp failed (disk full?)" whatever the reason, and left the temporary behind.
  const auto dir = temp_dir("archive_failures");
  std::filesystem::create_directories(dir);
  const auto file = dir / "checkpoint.bin";
  {
    io::ArchiveWriter a(file);
    a.value("step", std::uint64_t{7});
    a.commit();
  }
  const std::string first = slurp(file);
  // Never committed (an exception while writing): no temporary left.
  {
    io::ArchiveWriter a(file);
    a.value("step", std::uint64_t{8});
  }
  CHECK_FALSE(std::filesystem::exists(dir / "checkpoint.bin.tmp"));
  CHECK(slurp(file) == first);
#ifdef __linux__
  // The temporary on /dev/full: every write fails with ENOSPC, as on a full disk.
  if (std::filesystem::exists("/dev/full")) {
    std::filesystem::create_symlink("/dev/full", dir / "checkpoint.bin.tmp");
    std::string what;
    try {
      io::ArchiveWriter a(file);
      a.array("x", std::vector<double>(100000, 1.0));  // beyond the stream's buffer
      a.commit();
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    CHECK(what == "writing " + file.string() + " failed (No space left on device); an earlier one is left as it was");
    CHECK_FALSE(std::filesystem::is_symlink(dir / "checkpoint.bin.tmp"));
    CHECK(slurp(file) == first);
    io::ArchiveReader r(file);
    CHECK(r.value<std::uint64_t>("step") == 7);
  }
#endif
}

TEST_CASE("VTU of particles is well-formed with matching counts and exact values") {
  const auto dir = temp_dir("vtu");
  const std::vector<V3> pos = {{0.0, 0.0, 0.0}, {0.1, -0.2, 0.3}, {1e-3, 2.5, -7.0}};
  const std::vector<io::PointField> fields = {
      {"radius", std::vector<double>{0.05, 0.05, 0.025}},
      {"velocity", std::vector<V3>{{1, 0, 0}, {0, 1, 0}, {0, 0, -1.5}}},
      io::PointField::integers("id", std::vector<std::uint32_t>{7, 8, 4000000000u}),
  };
  const auto path = dir / "particles_000000.vtu";
  io::write_points_vtu(path, pos, fields);
  CHECK_FALSE(std::filesystem::exists(dir / "particles_000000.vtu.tmp"));

  const auto xml = parse_xml(slurp(path));
  CHECK(find(xml, "VTKFile").attrs.at("type") == "UnstructuredGrid");
  const auto& piece = find(xml, "Piece");
  CHECK(piece.attrs.at("NumberOfPoints") == "3");
  CHECK(piece.attrs.at("NumberOfCells") == "3");
  int arrays = 0;
  for (const auto& e : xml) {
    if (e.tag != "DataArray") continue;
    ++arrays;
    const auto values = numbers(e.text);
    const std::size_t comps = std::stoul(e.attrs.at("NumberOfComponents"));
    CHECK(e.attrs.at("format") == "ascii");
    if (e.parent == "Points") {
      CHECK(comps == 3);
      CHECK(values == std::vector<double>{0.0, 0.0, 0.0, 0.1, -0.2, 0.3, 1e-3, 2.5, -7.0});
    } else if (e.parent == "PointData") {
      CHECK(values.size() == 3 * comps);
    }
  }
  CHECK(arrays == 7);  // 3 point fields, points, connectivity, offsets, types
  CHECK(numbers(find(xml, "DataArray", "radius").text) == std::vector<double>{0.05, 0.05, 0.025});
  CHECK(numbers(find(xml, "DataArray", "velocity").text) == std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, -1.5});
  CHECK(find(xml, "DataArray", "id").attrs.at("type") == "Int64");
  CHECK(numbers(find(xml, "DataArray", "id").text) == std::vector<double>{7, 8, 4000000000.0});
  CHECK(numbers(find(xml, "DataArray", "connectivity").text) == std::vector<double>{0, 1, 2});
  CHECK(numbers(find(xml, "DataArray", "offsets").text) == std::vector<double>{1, 2, 3});
  CHECK(numbers(find(xml, "DataArray", "types").text) == std::vector<double>{1, 1, 1});

  CHECK_THROWS_WITH_AS(io::write_points_vtu(path, pos, {{"radius", std::vector<double>{1.0}}}),
                       doctest::Contains("field \"radius\" has 1 values for 3 points"), std::invalid_argument);

  io::write_points_vtu(dir / "empty.vtu", {});  // an empty frame is still a valid file
  CHECK(find(parse_xml(slurp(dir / "empty.vtu")), "Piece").attrs.at("NumberOfPoints") == "0");
}

TEST_CASE("base64 VTU carries the byte count and the raw values") {
  std::string s;
  io::detail::base64_encode(s, reinterpret_cast<const unsigned char*>("Man"), 3);
  io::detail::base64_encode(s, reinterpret_cast<const unsigned char*>("Ma"), 2);
  io::detail::base64_encode(s, reinterpret_cast<const unsigned char*>("M"), 1);
  CHECK(s == "TWFuTWE=TQ==");

  const auto dir = temp_dir("vtu64");
  const std::vector<V3> pos = {{0.1, 0.2, 0.3}, {-1.0, std::numeric_limits<double>::quiet_NaN(), 5e-324}};
  io::write_points_vtu(dir / "p.vtu", pos, {{"radius", std::vector<double>{0.5, 0.25}}}, io::VtkEncoding::base64);
  const auto xml = parse_xml(slurp(dir / "p.vtu"));
  CHECK(find(xml, "VTKFile").attrs.at("header_type") == "UInt64");
  for (const auto& e : xml) {
    if (e.tag != "DataArray" || e.parent != "Points") continue;
    CHECK(e.attrs.at("format") == "binary");
    const auto bytes = base64_decode(e.text);
    REQUIRE(bytes.size() == 8 + 6 * 8);
    std::uint64_t n = 0;
    std::memcpy(&n, bytes.data(), 8);
    CHECK(n == 48u);
    double v[6];
    std::memcpy(v, bytes.data() + 8, 48);
    CHECK(bits(v[0]) == bits(0.1));
    CHECK(bits(v[3]) == bits(-1.0));
    CHECK(std::isnan(v[4]));
    CHECK(bits(v[5]) == bits(5e-324));
  }
  const auto radius = base64_decode(find(xml, "DataArray", "radius").text);
  REQUIRE(radius.size() == 8 + 16);
  double r[2];
  std::memcpy(r, radius.data() + 8, 16);
  CHECK(r[0] == 0.5);
  CHECK(r[1] == 0.25);
}

TEST_CASE("VTP of bonds lists lines and cell data of matching length") {
  const auto dir = temp_dir("vtp_lines");
  const std::vector<V3> pts = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::array<icedem::Index, 2>> bonds = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}};
  const std::vector<io::CellField> fields = {
      {"force", std::vector<double>{1.5, -2.0, 0.0, 3e5, 7.0}},
      io::CellField::integers("broken", std::vector<bool>{false, false, true, false, true}),
  };
  io::write_lines_vtp(dir / "bonds.vtp", pts, bonds, fields);
  const auto xml = parse_xml(slurp(dir / "bonds.vtp"));
  CHECK(find(xml, "VTKFile").attrs.at("type") == "PolyData");
  const auto& piece = find(xml, "Piece");
  CHECK(piece.attrs.at("NumberOfPoints") == "4");
  CHECK(piece.attrs.at("NumberOfLines") == "5");
  CHECK(piece.attrs.at("NumberOfPolys") == "0");
  CHECK(find(xml, "DataArray", "force").parent == "CellData");
  CHECK(numbers(find(xml, "DataArray", "force").text) == std::vector<double>{1.5, -2.0, 0.0, 3e5, 7.0});
  CHECK(numbers(find(xml, "DataArray", "broken").text) == std::vector<double>{0, 0, 1, 0, 1});
  CHECK(numbers(find(xml, "DataArray", "connectivity").text) == std::vector<double>{0, 1, 1, 2, 2, 3, 3, 0, 0, 2});
  CHECK(numbers(find(xml, "DataArray", "offsets").text) == std::vector<double>{2, 4, 6, 8, 10});
  CHECK(find(xml, "DataArray", "connectivity").parent == "Lines");

  CHECK_THROWS_WITH_AS(io::write_lines_vtp(dir / "bad.vtp", pts, {{0, 4}}),
                       doctest::Contains("cell 0 refers to point 4 of 4"), std::invalid_argument);
  CHECK_THROWS_AS(io::write_lines_vtp(dir / "bad.vtp", pts, bonds, {{"force", std::vector<double>{1.0}}}),
                  std::invalid_argument);
  CHECK_FALSE(std::filesystem::exists(dir / "bad.vtp"));
}

TEST_CASE("VTP of a wall mesh lists its triangles") {
  const auto dir = temp_dir("vtp_mesh");
  icedem::geometry::TriangleMesh tet{
      "tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  io::write_mesh_vtp(dir / "walls" / "cone.vtp", tet, {{"pressure", std::vector<double>{1, 2, 3, 4}}});
  const auto xml = parse_xml(slurp(dir / "walls" / "cone.vtp"));
  const auto& piece = find(xml, "Piece");
  CHECK(piece.attrs.at("NumberOfPoints") == "4");
  CHECK(piece.attrs.at("NumberOfPolys") == "4");
  CHECK(piece.attrs.at("NumberOfLines") == "0");
  CHECK(find(xml, "DataArray", "connectivity").parent == "Polys");
  CHECK(numbers(find(xml, "DataArray", "connectivity").text) ==
        std::vector<double>{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3});
  CHECK(numbers(find(xml, "DataArray", "offsets").text) == std::vector<double>{3, 6, 9, 12});
  CHECK(numbers(find(xml, "DataArray", "pressure").text) == std::vector<double>{1, 2, 3, 4});

  io::write_mesh_vtp(dir / "plain.vtp", tet);  // cell fields are optional
  CHECK(find(parse_xml(slurp(dir / "plain.vtp")), "Piece").attrs.at("NumberOfPolys") == "4");
}

TEST_CASE("PVD index lists every frame of each group, rewritten after each frame") {
  const auto dir = temp_dir("pvd");
  io::PvdIndex index(dir);
  const std::vector<V3> pos = {{0, 0, 0}};
  for (int f = 0; f < 3; ++f) {
    const auto file = index.next_frame_path("particles", "vtu");
    io::write_points_vtu(file, pos);
    index.add("particles", 0.25 * f, file);
    // After each frame the index on disk is complete and valid.
    const auto xml = parse_xml(slurp(dir / "particles.pvd"));
    int datasets = 0;
    for (const auto& e : xml) datasets += e.tag == "DataSet";
    CHECK(datasets == f + 1);
  }
  icedem::geometry::TriangleMesh wall{"pile", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  io::write_mesh_vtp(dir / "walls_000000.vtp", wall);
  index.add("walls", 0.0, dir / "walls_000000.vtp");
  index.add("particles", 0.5, index.next_frame_path("particles", "vtu"));  // same time: replaces frame 2

  CHECK(index.groups() == std::vector<std::string>{"particles", "walls"});
  CHECK(index.pvd_path("walls") == dir / "walls.pvd");
  const auto xml = parse_xml(slurp(dir / "particles.pvd"));
  CHECK(find(xml, "VTKFile").attrs.at("type") == "Collection");
  std::vector<std::string> times, files;
  for (const auto& e : xml)
    if (e.tag == "DataSet") {
      CHECK(e.parent == "Collection");
      times.push_back(e.attrs.at("timestep"));
      files.push_back(e.attrs.at("file"));
    }
  CHECK(times == std::vector<std::string>{"0", "0.25", "0.5"});
  CHECK(files == std::vector<std::string>{"particles_000000.vtu", "particles_000001.vtu", "particles_000003.vtu"});
  REQUIRE(index.entries("particles").size() == 3);
  CHECK(index.entries("particles")[2].file == "particles_000003.vtu");
  CHECK(index.entries("bonds").empty());

  const auto walls = parse_xml(slurp(dir / "walls.pvd"));
  CHECK(find(walls, "DataSet").attrs.at("file") == "walls_000000.vtp");
  CHECK_FALSE(std::filesystem::exists(dir / "particles.pvd.tmp"));
  CHECK_THROWS_AS(index.add("particles", std::nan(""), dir / "x.vtu"), std::invalid_argument);
  CHECK_THROWS_AS(index.add("a/b", 1.0, dir / "x.vtu"), std::invalid_argument);
}

TEST_CASE("progress lines: format, rate limit, speed and time left") {
  CHECK(io::ProgressReporter::format_line(1.23, 90.0, 12345.0, 754.0) ==
        "t = 1.23 / 90 s  (1.4 %)  12345 steps/s  left ~ 0:12:34");
  CHECK(io::ProgressReporter::format_line(4500.0, 9000.0, 10.4, -1.0) ==
        "t = 4500 / 9000 s  (50.0 %)  10 steps/s  left ~ ?");
  CHECK(io::ProgressReporter::format_duration(0.4) == "0:00:00");
  CHECK(io::ProgressReporter::format_duration(25 * 3600 + 61) == "25:01:01");
  CHECK(io::ProgressReporter::format_duration(-1.0) == "?");
  CHECK(io::ProgressReporter::format_duration(std::numeric_limits<double>::infinity()) == "?");

  std::ostringstream os;
  io::ProgressReporter progress(os, 90.0, 2.0);
  CHECK_FALSE(progress.update_at(0.0, 0.0, 0));     // baseline
  CHECK_FALSE(progress.update_at(1.0, 0.5, 1000));  // within 2 s of the baseline: silent
  CHECK(progress.update_at(2.5, 1.0, 2500));        // 2500 steps in 2.5 s; 1 s simulated per 2.5 s
  CHECK(os.str() == "t = 1 / 90 s  (1.1 %)  1000 steps/s  left ~ 0:03:43\n");
  CHECK_FALSE(progress.update_at(4.0, 2.0, 4000));
  CHECK(progress.update_at(4.5, 3.0, 6500));  // 4000 steps and 2 s simulated in 2 s
  CHECK(os.str().substr(os.str().find('\n') + 1) == "t = 3 / 90 s  (3.3 %)  2000 steps/s  left ~ 0:01:27\n");
  progress.update_at(100.0, 90.0, 180000);
  os.str("");
  progress.finish_at(100.0);
  CHECK(os.str() == "done  t = 90 / 90 s  180000 steps in 0:01:40  (1800 steps/s)\n");
  progress.finish_at(200.0);  // only once
  CHECK(os.str() == "done  t = 90 / 90 s  180000 steps in 0:01:40  (1800 steps/s)\n");

  CHECK_THROWS_AS(io::ProgressReporter(os, 0.0), std::invalid_argument);
}

TEST_CASE("progress: the first line with its time left comes within 10 s of wall time, polled every step") {
  // The decision alone: a pure function of the wall time now and at the last line.
  CHECK_FALSE(io::ProgressReporter::line_due(1.9, 0.0, 2.0));
  CHECK(io::ProgressReporter::line_due(2.0, 0.0, 2.0));
  CHECK(io::ProgressReporter::line_due(9.0, 7.0, 2.0));
  CHECK_FALSE(io::ProgressReporter::line_due(5.0, 5.0, 0.0));  // no second line at the same instant
  // The probe is looked at after every step, whatever the records' interval, so a run whose
  // record interval takes minutes still prints its first line min_interval_s (2 s) in.
  std::ostringstream os;
  icedem::probes::Progress probe(os, 100.0);
  CHECK(icedem::probe_steps(probe, 1e-5) == 1);
  // Steps of 0.3 s of wall time each, 1e-5 s simulated: the line comes at step 7 (2.1 s),
  // with a time left, long before a record every 1000 steps (300 s) would have looked.
  io::ProgressReporter r(os, 100.0);
  CHECK_FALSE(r.update_at(0.0, 0.0, 0));
  std::uint64_t first = 0;
  for (std::uint64_t k = 1; k <= 1000 && first == 0; ++k)
    if (r.update_at(0.3 * double(k), 1e-5 * double(k), k)) first = k;
  CHECK(first == 7);
  CHECK(0.3 * double(first) <= 10.0);
  CHECK(os.str().find("left ~ ?") == std::string::npos);
}

TEST_CASE("gnuplot script names columns by header; missing gnuplot returns false") {
  const auto dir = temp_dir("plot");
  {
    io::CsvWriter csv(dir / "loads.csv", {"t", "Fx", "Fy"});
    for (int i = 0; i < 20; ++i) csv.row({0.1 * i, std::sin(0.1 * i), std::cos(0.1 * i)});
  }
  io::PlotSpec spec{.csv = dir / "loads.csv",
                    .x = "t",
                    .y = {"Fy"},
                    .titles = {"F_y on the cone"},
                    .title = "Ice load",
                    .x_label = "time [s]",
                    .y_label = "force [N]",
                    .png = dir / "plots" / "load.png",
                    .log_y = true};
  std::string why;
  const auto script = io::gnuplot_script(io::to_xy_plot(spec), why);
  REQUIRE(script.has_value());
  CHECK(script->find("set terminal pngcairo noenhanced size 1200,750") != std::string::npos);
  CHECK(script->find("set output 'load.png'\n") != std::string::npos);
  CHECK(script->find("set logscale y\n") != std::string::npos);
  CHECK(script->find("set logscale x\n") == std::string::npos);
  CHECK(script->find("plot '../loads.csv' skip 1 using 1:3 with lines lw 2 title 'F_y on the cone'\n") !=
        std::string::npos);

  CaptureCerr cerr;
  io::PlotSpec missing = spec;
  missing.gnuplot = "/nonexistent/gnuplot";
  CHECK_FALSE(io::plot_png(missing));
  CHECK(cerr.text.str().rfind("icedem: plot " + spec.png.string() + " skipped: \"/nonexistent/gnuplot\" not found",
                              0) == 0);
  CHECK(std::filesystem::exists(dir / "plots" / "load.gp"));  // kept for a later run

  io::PlotSpec bad_column = spec;
  bad_column.y = {"Fz"};
  CHECK_FALSE(io::plot_png(bad_column));
  CHECK(cerr.text.str().find("has no column \"Fz\"") != std::string::npos);

  // Data points from one file and a fitted line from another, each with its own style.
  {
    io::CsvWriter fit(dir / "fit.csv", {"t", "Ffit"});
    fit.row({0.0, 1.0});
    fit.row({2.0, -0.4});
  }
  io::XyPlotSpec xy{.series = {{dir / "loads.csv", "t", "Fx", "simulated", io::PlotStyle::points},
                               {dir / "fit.csv", "t", "Ffit", "fit", io::PlotStyle::lines}},
                    .x_label = "time [s]",
                    .y_label = "force [N]",
                    .png = dir / "fit.png"};
  const auto xy_script = io::gnuplot_script(xy, why);
  REQUIRE(xy_script.has_value());
  CHECK(xy_script->find("plot 'loads.csv' skip 1 using 1:2 with points pt 7 ps 1.2 title 'simulated', \\\n"
                        "     'fit.csv' skip 1 using 1:2 with lines lw 2 title 'fit'\n") != std::string::npos);
  if (io::detail::executable_found("gnuplot")) {
    CHECK(io::plot_png(xy));
    const std::string png = slurp(dir / "fit.png");
    CHECK(png.substr(0, 8) == "\x89PNG\r\n\x1a\n");
  }
}
