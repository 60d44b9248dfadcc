// SPDX-License-Identifier: MIT
// Parameter schema: defaults, config files, command-line overrides, error messages, config round trip.
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "icedem/io/params.hpp"
#include "support/doctest_config.hpp"

namespace io = icedem::io;

namespace {

struct IceParams {
  double thickness = 0.5;
  double density = 917.0;
  template <class V>
  void describe(V& v) {
    v("thickness", thickness, "m", io::above(0.0).upto(10.0), "ice thickness");
    v("density", density, "kg/m^3", io::range(800.0, 1000.0), "ice density");
  }
};

struct ScenarioParams {
  IceParams ice;
  int n_layers = 4;
  long seed = 42;
  std::size_t n_steps = 1000;
  float cfl = 0.2f;
  double t_end = 90.0;
  double water_level = 0.0;
  bool write_vtk = true;
  std::string output_dir = "out";
  std::string backend = "serial";
  template <class V>
  void describe(V& v) {
    v.group("ice", ice);
    v("n_layers", n_layers, "-", io::range(1, 100), "particles through the thickness");
    v("seed", seed, "-", "random seed");
    v("n_steps", n_steps, "-", io::at_least(1), "number of steps");
    v("cfl", cfl, "-", io::above(0.0).upto(1.0), "fraction of the critical time step");
    v("t_end", t_end, "s", io::above(0.0), "simulated duration");
    v("water_level", water_level, "m", "height of the water plane");
    v("write_vtk", write_vtk, "", "write VTK frames");
    v("output_dir", output_dir, "", "output folder");
    v("backend", backend, "", io::one_of({"serial", "omp", "cuda"}), "compute backend");
  }
};

// A struct whose own default breaks its range: parse must refuse it before any work starts.
struct BadDefault {
  double radius = -1.0;
  template <class V>
  void describe(V& v) {
    v("radius", radius, "m", io::above(0.0), "particle radius");
  }
};

struct DuplicateKey {
  double a = 1.0, b = 2.0;
  template <class V>
  void describe(V& v) {
    v("a", a, "m", "first");
    v("a", b, "m", "second");
  }
};

struct ReservedKey {
  std::string config;
  template <class V>
  void describe(V& v) {
    v("config", config, "", "clashes with --config");
  }
};

// Integers whose ranges reach 2^53, where doubles stop holding every integer, or end between two.
struct Seeds {
  std::uint64_t seed = 1;
  long long offset = 0;
  int layers = 3;
  template <class V>
  void describe(V& v) {
    v("seed", seed, "-", io::range(0.0, 9007199254740992.0), "random seed");
    v("offset", offset, "-", io::above(-9007199254740992.0).below(9007199254740992.0), "signed");
    v("layers", layers, "-", io::above(0.5).upto(3.5), "a fractional bound");
  }
};

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "icedem_test_params";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

/// The ParameterError message of parsing args into a default ScenarioParams ("" if none thrown).
template <class P = ScenarioParams>
std::string error_of(const std::vector<std::string>& args) {
  P p{};
  try {
    io::parse_args(p, args);
  } catch (const io::ParameterError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace

TEST_CASE("Range prints interval notation with unit and checks bounds") {
  CHECK(io::above(0.0).upto(10.0).to_string("m") == "(0, 10] m");
  CHECK(io::range(1, 100).to_string("-") == "[1, 100]");
  CHECK(io::at_least(0.0).to_string("s") == "[0, inf) s");
  CHECK(io::below(1.5).to_string() == "(-inf, 1.5)");
  CHECK(io::above(1e-9).below(0.25).to_string("Pa") == "(1e-09, 0.25) Pa");

  const auto r = io::above(0.0).upto(10.0);
  CHECK_FALSE(r.contains(0.0));
  CHECK(r.contains(1e-300));
  CHECK(r.contains(10.0));
  CHECK_FALSE(r.contains(10.000000000000002));
  CHECK_FALSE(io::Range{}.contains(std::numeric_limits<double>::quiet_NaN()));
  CHECK_FALSE(io::Range{}.contains(std::numeric_limits<double>::infinity()));
  CHECK(io::range(2.0, 2.0).contains(2.0));
  CHECK(io::above(2.0).upto(2.0).empty());
  CHECK_FALSE(io::range(2.0, 2.0).empty());
  CHECK(io::one_of({"a", "b"}).to_string() == "one of {a, b}");
}

TEST_CASE("no arguments give the struct's defaults") {
  ScenarioParams p;
  CHECK(io::parse_args(p, {}) == io::ParseOutcome::run);
  CHECK(p.ice.thickness == 0.5);
  CHECK(p.ice.density == 917.0);
  CHECK(p.n_layers == 4);
  CHECK(p.seed == 42);
  CHECK(p.n_steps == 1000u);
  CHECK(p.cfl == 0.2f);
  CHECK(p.write_vtk == true);
  CHECK(p.output_dir == "out");
  CHECK(p.backend == "serial");
}

TEST_CASE("command-line key=value and --key=value set values, nested keys use the group prefix") {
  ScenarioParams p;
  io::parse_args(p, {"ice.thickness=1.25", "--n_layers=12", "seed=-7", "n_steps=+5000", "cfl=0.35",
                     "--output_dir=/tmp/run 1", "backend=omp", "water_level=-2.5e-1"});
  CHECK(p.ice.thickness == 1.25);
  CHECK(p.n_layers == 12);
  CHECK(p.seed == -7);
  CHECK(p.n_steps == 5000u);
  CHECK(p.cfl == 0.35f);
  CHECK(p.output_dir == "/tmp/run 1");
  CHECK(p.backend == "omp");
  CHECK(p.water_level == -0.25);
  CHECK(p.ice.density == 917.0);  // untouched
}

TEST_CASE("config file is read first, command-line values override it wherever --config stands") {
  const auto cfg = temp_file("precedence.cfg",
                             "# level ice on a cone\n"
                             "\n"
                             "ice.thickness = 2.0   # m\n"
                             "  n_layers=8\n"
                             "output_dir = \"runs/a # b\"  # quoted: keeps the '#'\n"
                             "write_vtk = off\r\n");
  ScenarioParams p;
  io::parse_args(p, {"n_layers=10", "--config=" + cfg.string(), "t_end=30"});
  CHECK(p.ice.thickness == 2.0);
  CHECK(p.n_layers == 10);  // command line beats the file even though --config came later
  CHECK(p.output_dir == "runs/a # b");
  CHECK(p.write_vtk == false);
  CHECK(p.t_end == 30.0);

  ScenarioParams q;
  io::parse_args(q, {"--config", cfg.string()});
  CHECK(q.n_layers == 8);
  CHECK(q.ice.thickness == 2.0);

  ScenarioParams r;  // a later command-line value wins over an earlier one
  io::parse_args(r, {"n_layers=3", "n_layers=5"});
  CHECK(r.n_layers == 5);
}

TEST_CASE("unknown key names the key, a suggestion and where it came from") {
  CHECK(error_of({"cfl=0.1", "thikness=1"}) ==
        "unknown parameter \"thikness\" (from command line argument 2); did you mean \"ice.thickness\"? "
        "Run with --help to list all parameters.");
  CHECK(contains(error_of({"--n_layer=3"}), "did you mean \"n_layers\"?"));
  CHECK(contains(error_of({"Backend=omp"}), "did you mean \"backend\"?"));

  const auto cfg = temp_file("unknown.cfg", "# comment\nice.thickness = 1\nice.densty = 900\n");
  const std::string msg = error_of({"--config=" + cfg.string()});
  CHECK(contains(msg, "unknown parameter \"ice.densty\" (from " + cfg.string() + ":3)"));
  CHECK(contains(msg, "did you mean \"ice.density\"?"));
}

TEST_CASE("out-of-range values are refused with key, value, range and unit") {
  CHECK(error_of({"ice.thickness=-1"}) ==
        "parameter ice.thickness = \"-1\" (from command line argument 1) is out of range: allowed (0, 10] m");
  CHECK(error_of({"ice.thickness=10.5"}) ==
        "parameter ice.thickness = \"10.5\" (from command line argument 1) is out of range: allowed (0, 10] m");
  CHECK(error_of({"ice.thickness=0"}) ==
        "parameter ice.thickness = \"0\" (from command line argument 1) is out of range: allowed (0, 10] m");
  CHECK(error_of({"n_layers=0"}) ==
        "parameter n_layers = \"0\" (from command line argument 1) is out of range: allowed [1, 100]");
  CHECK(error_of({"ice.density=1200"}) ==
        "parameter ice.density = \"1200\" (from command line argument 1) is out of range: allowed [800, 1000] kg/m^3");
  CHECK(error_of({"ice.thickness=nan"}) ==
        "parameter ice.thickness = \"nan\" (from command line argument 1) is out of range: allowed (0, 10] m");
  CHECK(error_of({"water_level=inf"}) ==
        "parameter water_level = \"inf\" (from command line argument 1) is out of range: allowed any finite value");

  const auto cfg = temp_file("range.cfg", "ice.thickness = 0.5\nt_end = -3\n");
  CHECK(error_of({"--config=" + cfg.string()}) ==
        "parameter t_end = \"-3\" (from " + cfg.string() + ":2) is out of range: allowed (0, inf) s");
}

TEST_CASE("an integer is compared with its range exactly, beyond the 2^53 a double holds") {
  // Found by tools/hostile-inputs.sh: seed = 9007199254740993 (2^53 + 1) passed the range
  // [0, 2^53] of the floe field's seed as double(x), which rounds it to 2^53.
  CHECK(error_of<Seeds>({"seed=9007199254740992"}).empty());
  CHECK(error_of<Seeds>({"seed=9007199254740993"}) ==
        "parameter seed = \"9007199254740993\" (from command line "
        "argument 1) is out of range: allowed [0, 9007199254740992]");
  CHECK(contains(error_of<Seeds>({"seed=18446744073709551615"}), "is out of range"));
  CHECK(error_of<Seeds>({"offset=9007199254740991"}).empty());
  CHECK(contains(error_of<Seeds>({"offset=9007199254740993"}), "is out of range"));
  CHECK(contains(error_of<Seeds>({"offset=-9007199254740993"}), "is out of range"));
  CHECK(contains(error_of<Seeds>({"offset=-9223372036854775808"}), "is out of range"));
  CHECK(error_of<Seeds>({"layers=1"}).empty());
  CHECK(error_of<Seeds>({"layers=3"}).empty());
  CHECK(contains(error_of<Seeds>({"layers=0"}), "is out of range"));
  CHECK(contains(error_of<Seeds>({"layers=4"}), "is out of range"));
  // The bounds beyond the type's own range: every value of it inside, or none.
  CHECK(io::range(-1e300, 1e300).contains(std::numeric_limits<std::int64_t>::min()));
  CHECK(io::range(-1e300, 1e300).contains(std::numeric_limits<std::uint64_t>::max()));
  CHECK_FALSE(io::at_least(1e300).contains(std::numeric_limits<std::uint64_t>::max()));
  CHECK_FALSE(io::upto(-1.0).contains(std::uint64_t{0}));
  CHECK(io::above(-0.5).contains(std::uint64_t{0}));
  CHECK_FALSE(io::below(0.0).contains(0));
  CHECK(io::upto(0.0).contains(0));
}

TEST_CASE("malformed numbers are refused") {
  CHECK(error_of({"ice.thickness=1.2.3"}) ==
        "parameter ice.thickness = \"1.2.3\" (from command line argument 1) is not a valid double: expected a "
        "number such as 0.5 or 2e-3; allowed (0, 10] m");
  CHECK(contains(error_of({"ice.thickness="}), "empty value"));
  CHECK(contains(error_of({"ice.thickness=abc"}), "is not a valid double"));
  CHECK(contains(error_of({"ice.thickness=0x10"}), "is not a valid double"));
  CHECK(contains(error_of({"n_layers=1.5"}),
                 "parameter n_layers = \"1.5\" (from command line argument 1) is not a valid int"));
  CHECK(contains(error_of({"n_layers=1e3"}), "is not a valid int: expected an integer"));
  CHECK(contains(error_of({"n_layers=99999999999"}), "does not fit in type int"));
  CHECK(contains(error_of({"n_steps=-1"}), "is not a valid size_t: expected a non-negative integer"));
  CHECK(contains(error_of({"cfl=1e60"}), "does not fit in type float"));
  CHECK(contains(error_of({"ice.thickness=0.5 m"}), "write the number without its unit (m is implied): 0.5"));
  CHECK(contains(error_of({"ice.thickness"}), "parameter ice.thickness needs a value"));
  CHECK(contains(error_of({"-n_layers=3"}), "unrecognised option \"-n_layers=3\""));

  ScenarioParams p;  // a refused value leaves the struct unchanged
  CHECK_THROWS_AS(io::parse_args(p, {"ice.thickness=1.2.3"}), io::ParameterError);
  CHECK(p.ice.thickness == 0.5);
}

TEST_CASE("bool parsing accepts the usual spellings and a bare --flag") {
  for (const char* t : {"true", "1", "yes", "on", "TRUE", "On"}) {
    ScenarioParams p;
    p.write_vtk = false;
    io::parse_args(p, {std::string("write_vtk=") + t});
    CHECK(p.write_vtk == true);
  }
  for (const char* f : {"false", "0", "no", "off", "False"}) {
    ScenarioParams p;
    io::parse_args(p, {std::string("write_vtk=") + f});
    CHECK(p.write_vtk == false);
  }
  ScenarioParams p;
  p.write_vtk = false;
  io::parse_args(p, {"--write_vtk"});
  CHECK(p.write_vtk == true);
  CHECK(error_of({"write_vtk=maybe"}) ==
        "parameter write_vtk = \"maybe\" (from command line argument 1) is not a valid bool: expected true or "
        "false (also accepted: 1/0, yes/no, on/off); allowed true or false");
}

TEST_CASE("one_of restricts a string to its listed values") {
  ScenarioParams p;
  io::parse_args(p, {"backend=cuda"});
  CHECK(p.backend == "cuda");
  CHECK(
      error_of({"backend=gpu"}) ==
      "parameter backend = \"gpu\" (from command line argument 1) is not allowed: expected one of {serial, omp, cuda}");
  CHECK(contains(error_of({"backend=Serial"}), "is not allowed"));  // exact spelling only
}

TEST_CASE("nested groups give dotted keys in schema and suggestions") {
  std::ostringstream os;
  io::print_schema(os, ScenarioParams{});
  std::vector<std::string> keys;
  std::istringstream lines(os.str());
  for (std::string line; std::getline(lines, line);) keys.push_back(line.substr(0, line.find(' ')));
  REQUIRE(keys.size() == 12);
  CHECK(keys[0] == "parameter");
  CHECK(keys[1] == "ice.thickness");
  CHECK(keys[2] == "ice.density");
  CHECK(keys[3] == "n_layers");
  CHECK(contains(error_of({"thickness=1"}), "did you mean \"ice.thickness\"?"));
}

TEST_CASE("print_schema lists name, type, unit, default, range and description") {
  std::ostringstream os;
  io::print_schema(os, ScenarioParams{});
  std::istringstream lines(os.str());
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    rows.push_back(w);
  }
  REQUIRE(rows.size() == 12);
  CHECK(rows[0] == std::vector<std::string>{"parameter", "type", "unit", "default", "allowed", "description"});
  CHECK(rows[1] ==
        std::vector<std::string>{"ice.thickness", "double", "m", "0.5", "(0,", "10]", "m", "ice", "thickness"});
  CHECK(rows[3] == std::vector<std::string>{"n_layers", "int", "-", "4", "[1,", "100]", "particles", "through", "the",
                                            "thickness"});
  CHECK(rows[5] == std::vector<std::string>{"n_steps", "size_t", "-", "1000", "[1,", "inf)", "number", "of", "steps"});
  CHECK(rows[9] ==
        std::vector<std::string>{"write_vtk", "bool", "-", "true", "true", "or", "false", "write", "VTK", "frames"});
  CHECK(rows[10] == std::vector<std::string>{"output_dir", "string", "-", "out", "-", "output", "folder"});
  CHECK(rows[11] == std::vector<std::string>{"backend", "string", "-", "serial", "one", "of", "{serial,", "omp,",
                                             "cuda}", "compute", "backend"});
}

TEST_CASE("--help returns help without parsing anything else") {
  ScenarioParams p;
  CHECK(io::parse_args(p, {"ice.thickness=-5", "--help"}) == io::ParseOutcome::help);
  CHECK(p.ice.thickness == 0.5);
  CHECK(io::parse_args(p, {"-h"}) == io::ParseOutcome::help);

  std::ostringstream os;
  io::print_help(os, p, "cone");
  CHECK(os.str().rfind("usage: cone [--config=FILE] [key=value ...]\n", 0) == 0);
  CHECK(contains(os.str(), "ice.thickness"));
}

TEST_CASE("parse(argc, argv) returns validated values and throws on bad input") {
  std::string a0 = "prog", a1 = "n_layers=7", a2 = "--ice.thickness=0.75";
  char* argv[] = {a0.data(), a1.data(), a2.data()};
  const auto p = io::parse<ScenarioParams>(3, argv);
  REQUIRE(p.has_value());
  CHECK(p->n_layers == 7);
  CHECK(p->ice.thickness == 0.75);

  std::string bad = "n_layers=1000";
  char* argv_bad[] = {a0.data(), bad.data()};
  CHECK_THROWS_AS(io::parse<ScenarioParams>(2, argv_bad), io::ParameterError);
}

TEST_CASE("parse(argc, argv) with --help prints the schema and returns no parameters, without ending the process") {
  std::string a0 = "prog", a1 = "--help";
  char* argv[] = {a0.data(), a1.data()};
  std::ostringstream os;
  const auto p = io::parse<ScenarioParams>(2, argv, os);
  CHECK_FALSE(p.has_value());
  CHECK(os.str().rfind("usage: prog [--config=FILE] [key=value ...]\n", 0) == 0);
  CHECK(contains(os.str(), "n_layers"));
}

TEST_CASE("config-file errors name the file and line") {
  const auto no_eq = temp_file("no_eq.cfg", "n_layers = 3\nthickness 2\n");
  CHECK(error_of({"--config=" + no_eq.string()}) ==
        no_eq.string() + ":2: expected \"key = value\", got \"thickness 2\"");

  const auto twice = temp_file("twice.cfg", "n_layers = 3\n# again\nn_layers = 4\n");
  CHECK(error_of({"--config=" + twice.string()}) == twice.string() + ":3: parameter n_layers is already set on line 1");

  const auto open_quote = temp_file("quote.cfg", "output_dir = \"abc\n");
  CHECK(contains(error_of({"--config=" + open_quote.string()}), open_quote.string() + ":1: unterminated quote"));

  CHECK(error_of({"--config=/nonexistent/icedem.cfg"}) ==
        "cannot open config file \"/nonexistent/icedem.cfg\" (from command line argument 1)");
  CHECK(error_of({"--config"}) == "--config needs a file name (command line argument 1)");
  // A directory or a device opens as a stream: it would read as an empty file, or never end.
  const auto folder = std::filesystem::temp_directory_path();
  CHECK(contains(error_of({"--config=" + folder.string()}), "is not a regular file"));
  CHECK(
      contains(error_of({"--config=/dev/zero"}), "\"/dev/zero\" (from command line argument 1) is not a regular file"));
}

TEST_CASE("a damaged config file's bytes are shown escaped and cut short, so the message keeps its file and line") {
  // Found by tools/hostile-inputs.sh: a NUL byte in a value ended the message there (what() is
  // a C string), before the file and the line; a file of random bytes sent them to the terminal.
  const auto nul = temp_file("nul.cfg", std::string("ice.thickness = 0.1\0x\n", 22));
  CHECK(error_of({"--config=" + nul.string()}) ==
        "parameter ice.thickness = \"0.1\\x00x\" (from " + nul.string() +
            ":1) is not a valid double: expected a number such as 0.5 or 2e-3; allowed (0, 10] m");
  const auto key = temp_file("key.cfg", std::string("thick\x1b[2Jness = 1\n"));
  CHECK(contains(error_of({"--config=" + key.string()}),
                 "unknown parameter \"thick\\x1b[2Jness\" (from " + key.string() + ":1)"));
  // A long line is cut at 200 bytes (its trailing CR is trimmed with the blanks).
  const auto line = temp_file("line.cfg", std::string(1000, 'a') + "\r\n");
  const std::string m = error_of({"--config=" + line.string()});
  CHECK(m == line.string() + ":1: expected \"key = value\", got \"" + std::string(200, 'a') + "... (1000 bytes)\"");
}

TEST_CASE("every value is validated, defaults included; validate rechecks edits in code") {
  CHECK(error_of<BadDefault>({}) ==
        "parameter radius = \"-1\" (from default value) is out of range: allowed (0, inf) m");

  ScenarioParams p;
  CHECK_NOTHROW(io::validate(p));
  p.ice.thickness = 20.0;
  try {
    io::validate(p);
    FAIL("validate accepted a thickness of 20 m");
  } catch (const io::ParameterError& e) {
    CHECK(std::string(e.what()) == "parameter ice.thickness = \"20\" is out of range: allowed (0, 10] m");
  }
  p.ice.thickness = 1.0;
  p.backend = "fpga";
  CHECK_THROWS_WITH_AS(io::validate(p),
                       "parameter backend = \"fpga\" is not allowed: expected one of {serial, omp, cuda}",
                       io::ParameterError);
}

TEST_CASE("schema mistakes are programming errors") {
  DuplicateKey d;
  CHECK_THROWS_WITH_AS(io::parse_args(d, {}), "icedem::io schema: parameter a is declared twice", std::logic_error);
  ReservedKey r;
  CHECK_THROWS_WITH_AS(io::parse_args(r, {}), "icedem::io schema: \"config\" is reserved", std::logic_error);
}

TEST_CASE("write_config round-trips every value exactly through parse") {
  ScenarioParams p;
  p.ice.thickness = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  p.ice.density = 916.9999999999999;
  p.n_layers = 77;
  p.seed = -1234567890123L;
  p.n_steps = 18446744073709551615ull;
  p.cfl = 1.0f / 3.0f;
  p.t_end = 1e-300;
  p.water_level = -0.0;
  p.write_vtk = false;
  p.output_dir = "  runs/\"quoted\" # not a comment\\x ";
  p.backend = "cuda";

  std::ostringstream os;
  io::write_config(os, p);
  CHECK(contains(os.str(), "# ice thickness [m], allowed (0, 10] m\nice.thickness = 0.30000000000000004\n"));
  CHECK(contains(os.str(), "\nn_steps = 18446744073709551615\n"));
  const auto cfg = temp_file("roundtrip.cfg", os.str());

  ScenarioParams q;
  io::parse_args(q, {"--config=" + cfg.string()});
  CHECK(std::bit_cast<std::uint64_t>(q.ice.thickness) == std::bit_cast<std::uint64_t>(p.ice.thickness));
  CHECK(std::bit_cast<std::uint64_t>(q.ice.density) == std::bit_cast<std::uint64_t>(p.ice.density));
  CHECK(q.n_layers == 77);
  CHECK(q.seed == -1234567890123L);
  CHECK(q.n_steps == 18446744073709551615ull);
  CHECK(std::bit_cast<std::uint32_t>(q.cfl) == std::bit_cast<std::uint32_t>(p.cfl));
  CHECK(std::bit_cast<std::uint64_t>(q.t_end) == std::bit_cast<std::uint64_t>(p.t_end));
  CHECK(std::bit_cast<std::uint64_t>(q.water_level) == std::bit_cast<std::uint64_t>(-0.0));
  CHECK(q.write_vtk == false);
  CHECK(q.output_dir == p.output_dir);
  CHECK(q.backend == "cuda");

  std::ostringstream again;  // writing the parsed copy gives the same file
  io::write_config(again, q);
  CHECK(again.str() == os.str());
}
