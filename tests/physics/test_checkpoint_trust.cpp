// SPDX-License-Identifier: MIT
// Checkpoints you can trust (issue 15, item 2): a changed byte, another format version, an
// edited step or time, a NaN position or a healed bond are refused with a message naming the
// file and what is wrong, even where the checksum was recomputed after the edit; a resume whose
// drive or ramp differs from the checkpoint's run is refused even when params.cfg was edited to
// match; a fresh run removes an earlier run's checkpoint; records are replaced whole on resume.
#include "support/doctest_config.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "icedem/icedem.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"
#include "support/cone_case.hpp"

namespace {

using namespace icedem;
using Config = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::ParallelBond<double>,
                        integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
using Cone = scenarios::LevelIceCone;
namespace fs = std::filesystem;

/// A path in a folder of this process's own under the system's temporary folder, removed at
/// exit: test runs side by side (two builds' ctest) do not touch each other's files.
fs::path temp(const std::string& name) {
  struct Folder {
    fs::path path = fs::temp_directory_path() / ("icedem_trust_" + std::to_string(std::random_device{}()));
    Folder() { fs::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path / name;
}

/// The small case of test_checkpoint.cpp, in a folder of its own.
Cone::Params small(const std::string& dir = "icedem_trust") {
  Cone::Params p = test::small_cone();
  p.output_dir = temp(dir).string();
  return p;
}

using test::advance;

std::vector<char> read_bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const fs::path& f, const std::vector<char>& b) {
  std::ofstream(f, std::ios::binary | std::ios::trunc).write(b.data(), std::streamsize(b.size()));
}
std::string slurp(const fs::path& f) {
  const auto b = read_bytes(f);
  return {b.begin(), b.end()};
}

/// Where the data of record `name` starts in an archive's bytes (io/archive.hpp's layout).
std::size_t record_data(const std::vector<char>& b, const std::string& name) {
  std::size_t pos = sizeof io::archive_magic + sizeof io::archive_version;
  while (pos + io::archive_trailer_bytes < b.size()) {
    std::uint32_t len = 0, size = 0;
    std::uint64_t count = 0;
    std::memcpy(&len, &b[pos], 4);
    const std::string got(&b[pos + 4], len);
    std::memcpy(&size, &b[pos + 4 + len], 4);
    std::memcpy(&count, &b[pos + 8 + len], 8);
    pos += 16 + len;
    if (got == name) return pos;
    pos += std::size_t(size) * count;
  }
  FAIL("no record " << name);
  return 0;
}
template <class U>
U get(const std::vector<char>& b, std::size_t at) {
  U v;
  std::memcpy(&v, &b[at], sizeof v);
  return v;
}
template <class U>
void put(std::vector<char>& b, std::size_t at, const U& v) {
  std::memcpy(&b[at], &v, sizeof v);
}
/// Recomputes the checksum of an edited archive: an edit made by someone who knows the format.
void reseal(std::vector<char>& b) {
  const std::size_t end = b.size() - io::archive_trailer_bytes;
  put(b, end + sizeof io::archive_trailer_tag, io::fnv1a64(b.data(), end));
}

/// A checkpoint of the small case 100 steps after the first bond broke (built once).
const fs::path& broken_checkpoint() {
  static const fs::path file = [] {
    const auto p = small();
    const fs::path f = temp("icedem_trust_broken.bin");
    auto sim = Cone::build<Config>(p);
    const auto total = static_cast<std::uint64_t>(p.t_end / double(sim.dt()));
    while (sim.broken_bond_count() == 0 && sim.step_count() < total) advance(sim, p, sim.step_count() + 50);
    advance(sim, p, sim.step_count() + 100);
    REQUIRE(sim.broken_bond_count() > 0);
    sim.save_checkpoint(f);
    return f;
  }();
  return file;
}

/// Restores `bytes` (written to a file of their own) into a fresh simulation of the small case
/// and returns the message it was refused with; checks that the simulation kept its state.
std::string refusal(const std::vector<char>& bytes, const std::string& name) {
  const fs::path f = temp(name);
  write_bytes(f, bytes);
  const auto p = small();
  auto sim = Cone::build<Config>(p);
  const auto before = sim.state();
  std::string message;
  try {
    sim.restore_checkpoint(f);
  } catch (const std::exception& e) {
    message = e.what();
  }
  CHECK(sim.step_count() == 0);
  CHECK(sim.state().x == before.x);
  CHECK(message.find(f.string()) != std::string::npos);  // every message names the file
  return message;
}

}  // namespace

TEST_CASE("checkpoint trust: an untouched checkpoint restores; a changed byte is refused by its checksum") {
  const auto& file = broken_checkpoint();
  auto sim = Cone::build<Config>(small());
  sim.restore_checkpoint(file);
  CHECK(sim.step_count() > 0);
  CHECK(sim.broken_bond_count() > 0);

  const auto good = read_bytes(file);
  // One bit flipped in the middle of the positions, then in the record of the step count,
  // then in the stored checksum itself.
  for (const std::size_t at : {record_data(good, "x") + 1000, record_data(good, "step"), good.size() - 1}) {
    auto bad = good;
    bad[at] = char(bad[at] ^ 0x10);
    const auto m = refusal(bad, "icedem_trust_flip.bin");
    CHECK_MESSAGE(m.find("is damaged: its checksum (FNV-1a 64") != std::string::npos, m);
  }
  // A file cut short has lost its trailer.
  auto cut = good;
  cut.resize(good.size() - 5);
  const auto m = refusal(cut, "icedem_trust_cut.bin");
  CHECK_MESSAGE(m.find("is truncated: it does not end with the checksum trailer") != std::string::npos, m);
}

TEST_CASE("checkpoint trust: another format version is refused by its version, before its checksum") {
  auto bad = read_bytes(broken_checkpoint());
  put<std::uint32_t>(bad, sizeof io::archive_magic, io::archive_version - 1);
  const auto m = refusal(bad, "icedem_trust_version.bin");
  CHECK_MESSAGE(m.find("archive version " + std::to_string(io::archive_version - 1) + ", this build reads " +
                       std::to_string(io::archive_version)) != std::string::npos,
                m);
}

TEST_CASE("checkpoint trust: an edited step or time is refused, even with a recomputed checksum") {
  const auto good = read_bytes(broken_checkpoint());
  const std::size_t at_step = record_data(good, "step"), at_time = record_data(good, "time");
  const auto step = get<std::uint64_t>(good, at_step);
  const double time = get<double>(good, at_time);
  REQUIRE(time == double(step) * double(Cone::build<Config>(small()).dt()));  // the invariant held as written
  {
    auto bad = good;  // the step count moved: the time axis would restart elsewhere
    put<std::uint64_t>(bad, at_step, step + 1);
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_step.bin");
    CHECK_MESSAGE(m.find("is not its step " + std::to_string(step + 1) + " x dt") != std::string::npos, m);
  }
  {
    auto bad = good;
    put<double>(bad, at_time, time * 1.5);
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_time.bin");
    CHECK_MESSAGE(m.find("is not its step " + std::to_string(step) + " x dt") != std::string::npos, m);
  }
  {
    auto bad = good;
    put<double>(bad, at_time, -time);
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_negative.bin");
    CHECK_MESSAGE(m.find("is negative or not finite") != std::string::npos, m);
  }
  {
    auto bad = good;  // a huge step with its matching time: beyond the 32-bit break steps
    const std::uint64_t huge = std::uint64_t(1) << 40;
    put<std::uint64_t>(bad, at_step, huge);
    put<double>(bad, at_time, double(huge) * (time / double(step)));
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_huge.bin");
    CHECK_MESSAGE(m.find("is damaged") != std::string::npos, m);
  }
}

TEST_CASE("checkpoint trust: a NaN position or velocity, or a healed bond, is refused with a recomputed checksum") {
  const auto good = read_bytes(broken_checkpoint());
  {
    auto bad = good;
    put<double>(bad, record_data(good, "x") + 7 * 24 + 8, std::numeric_limits<double>::quiet_NaN());  // element 7, y
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_nan.bin");
    CHECK_MESSAGE(m.find("is damaged: the position of element 7 is not finite") != std::string::npos, m);
  }
  {
    auto bad = good;
    put<double>(bad, record_data(good, "v") + 3 * 24, std::numeric_limits<double>::infinity());
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_inf.bin");
    CHECK_MESSAGE(m.find("the velocity of element 3 is not finite") != std::string::npos, m);
  }
  {
    // The first broken bond's break step cleared: the bond would act again.
    auto bad = good;
    const std::size_t at = record_data(good, "break_step");
    std::size_t b = 0;
    while (get<std::uint32_t>(good, at + 4 * b) == 0xffffffffu) ++b;
    put<std::uint32_t>(bad, at + 4 * b, 0xffffffffu);
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_heal.bin");
    CHECK_MESSAGE(m.find("bond " + std::to_string(b) + " is broken without a break step") != std::string::npos, m);
  }
  {
    // Found by tools/hostile-inputs.sh: a position of 1e300 m was restored; the run went on
    // with the element's bonds torn and said nothing.
    auto bad = good;
    put<double>(bad, record_data(good, "x") + 4 * 24, 1e300);  // element 4, x
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_far.bin");
    CHECK_MESSAGE(m.find("is damaged: the position of element 4 (1.0000000000000001e+300, ") != std::string::npos, m);
    CHECK_MESSAGE(m.find(") m lies beyond the 10000000 m a model can reach") != std::string::npos, m);
  }
  // Found by tools/hostile-inputs.sh: a NaN in a bond's state was restored, and the run guard
  // then blamed the time step; a NaN in a contact history was restored unseen.
  {
    auto bad = good;
    put<double>(bad, record_data(good, "bond_state") + 5 * sizeof(Config::bond::State),
                std::numeric_limits<double>::quiet_NaN());  // bond 5's rest length
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_bond_state.bin");
    CHECK_MESSAGE(m.find("is damaged: the state of bond 5 is not finite") != std::string::npos, m);
  }
  {
    auto bad = good;
    put<double>(bad, record_data(good, "bond_history") + 8, std::numeric_limits<double>::infinity());
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_bond_history.bin");
    CHECK_MESSAGE(m.find("is damaged: the contact history of bond 0 is not finite") != std::string::npos, m);
  }
  {
    auto bad = good;
    const std::size_t at = record_data(good, "wall_history");
    REQUIRE(get<std::uint64_t>(good, at - 8) > 0);  // the count before the data: wall contacts there are
    put<double>(bad, at, std::numeric_limits<double>::quiet_NaN());
    reseal(bad);
    const auto m = refusal(bad, "icedem_trust_wall_history.bin");
    CHECK_MESSAGE(m.find("is damaged: the contact history of wall contact slot 0 is not finite") != std::string::npos,
                  m);
  }
}

TEST_CASE("checkpoint trust: a resume with another drift_speed or ramp_time is refused, params.cfg edited or not") {
  auto p = small("icedem_trust_params");
  fs::remove_all(p.output_dir);
  p.wall_limit = 1e-9;  // stops at the first sample with a checkpoint
  std::ostringstream log;
  {
    auto sim = Cone::build<Config>(p);
    CHECK(Cone::run(sim, p, log).stopped_at > 0);
  }
  const fs::path dir = p.output_dir, cfg = dir / "params.cfg";
  const std::string cfg_text = slurp(cfg);
  p.wall_limit = 0;
  p.resume = 1;
  auto edit_cfg = [&](const std::string& from, const std::string& to) {
    std::string t = cfg_text;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    std::ofstream(cfg, std::ios::trunc) << t;
  };
  {
    auto q = p;
    q.drift_speed = 0.6;
    auto sim = Cone::build<Config>(q);
    // params.cfg as the run wrote it: its check names the key and the file.
    CHECK_THROWS_WITH_AS(Cone::run(sim, q, log), doctest::Contains("drift_speed (0.5 -> 0.6)"), io::ParameterError);
    const std::string its_cfg = "(its " + cfg.string() + ")";
    CHECK_THROWS_WITH_AS(Cone::run(sim, q, log), doctest::Contains(its_cfg.c_str()), io::ParameterError);
    // params.cfg edited to match: the checkpoint's own copy of the parameters refuses.
    edit_cfg("\ndrift_speed = 0.5\n", "\ndrift_speed = 0.6\n");
    CHECK_THROWS_WITH_AS(Cone::run(sim, q, log),
                         doctest::Contains("checkpoint.bin was written by a run with other parameters: drift_speed "
                                           "(0.5 -> 0.6)"),
                         io::ParameterError);
    CHECK(sim.step_count() == 0);
  }
  {
    auto q = p;
    q.ramp_time = 0.04;
    edit_cfg("\nramp_time = 0.05\n", "\nramp_time = 0.04\n");
    auto sim = Cone::build<Config>(q);
    CHECK_THROWS_WITH_AS(Cone::run(sim, q, log), doctest::Contains("ramp_time (0.05 -> 0.04)"), io::ParameterError);
  }
  {
    // params.cfg emptied: refused as empty, not as a run of every default (found by
    // tools/hostile-inputs.sh: the message listed the keys the run had set, naming no file).
    std::ofstream(cfg, std::ios::trunc).flush();
    auto sim = Cone::build<Config>(p);
    CHECK_THROWS_WITH_AS(Cone::run(sim, p, log), doctest::Contains("params.cfg is empty"), io::ParameterError);
  }
  {
    // A checkpoint of the library call (no parameters stored) is no checkpoint of this program.
    std::ofstream(cfg, std::ios::trunc) << cfg_text;
    auto sim = Cone::build<Config>(p);
    auto other = Cone::build<Config>(p);
    advance(other, p, sim.step_count() + 10);
    other.save_checkpoint(dir / "checkpoint.bin");
    CHECK_THROWS_WITH_AS(Cone::run(sim, p, log), doctest::Contains("holds no parameters of the run that wrote it"),
                         io::ParameterError);
  }
}

TEST_CASE("checkpoint trust: a fresh run removes an earlier run's checkpoint; records must reach the checkpoint") {
  auto p = small("icedem_trust_stale");
  fs::remove_all(p.output_dir);
  const fs::path dir = p.output_dir;
  std::ostringstream log;
  p.wall_limit = 1e-9;
  {
    auto sim = Cone::build<Config>(p);
    Cone::run(sim, p, log);
  }
  REQUIRE(fs::exists(dir / "checkpoint.bin"));
  p.wall_limit = 0;
  // Records cut short (a kill in an older build's rewrite) or emptied: refused, not resumed.
  {
    const std::string loads = slurp(dir / "loads.csv");
    std::ofstream(dir / "loads.csv", std::ios::trunc) << loads.substr(0, loads.find('\n') + 1);
    auto q = p;
    q.resume = 1;
    auto sim = Cone::build<Config>(q);
    CHECK_THROWS_WITH(Cone::run(sim, q, log), doctest::Contains("loads.csv holds 0 rows up to the checkpoint's t ="));
    std::ofstream(dir / "loads.csv", std::ios::trunc) << loads;
  }
  // Run B, not resumed, with another drift and without checkpoints, in the same folder.
  auto b = p;
  b.drift_speed = 0.6;
  b.t_end = 0.04;
  std::ostringstream b_log;
  {
    auto sim = Cone::build<Config>(b);
    Cone::run(sim, b, b_log);
  }
  CHECK_MESSAGE(b_log.str().find("removed " + (dir / "checkpoint.bin").string() +
                                 " of an earlier run (this run starts afresh: resume = 0)") != std::string::npos,
                b_log.str());
  CHECK(!fs::exists(dir / "checkpoint.bin"));
  // Nothing is left to continue A's state under B's records.
  b.resume = 1;
  b.t_end = 0.08;
  auto sim = Cone::build<Config>(b);
  CHECK_THROWS_WITH_AS(Cone::run(sim, b, log), doctest::Contains("checkpoint.bin does not exist"), io::ParameterError);
}

TEST_CASE("checkpoint trust: a resume killed during its rewrite of the records leaves the old files whole") {
  // The uncut run.
  const auto whole_p = small("icedem_trust_whole");
  fs::remove_all(whole_p.output_dir);
  std::ostringstream log;
  {
    auto sim = Cone::build<Config>(whole_p);
    Cone::run(sim, whole_p, log);
  }
  // Part one ends at t = 0.06 s with its checkpoint; a later run went on past it and wrote more
  // rows (killed before its next checkpoint); a resume killed while writing the new loads.csv
  // left half of loads.csv.tmp beside the old files.
  auto p = small("icedem_trust_rewrite");
  fs::remove_all(p.output_dir);
  const fs::path dir = p.output_dir;
  p.t_end = 0.06;
  p.checkpoint_every = 0.06;
  {
    auto sim = Cone::build<Config>(p);
    Cone::run(sim, p, log);
  }
  const auto checkpoint = read_bytes(dir / "checkpoint.bin");
  p.t_end = 0.1;
  p.resume = 1;
  {
    auto sim = Cone::build<Config>(p);
    Cone::run(sim, p, log);
  }
  write_bytes(dir / "checkpoint.bin", checkpoint);
  const std::string loads = slurp(dir / "loads.csv");
  std::ofstream(dir / "loads.csv.tmp", std::ios::trunc) << loads.substr(0, loads.size() / 3);
  std::ofstream(dir / "breaks.csv.tmp", std::ios::trunc) << "t,x,y";
  p.t_end = whole_p.t_end;
  p.checkpoint_every = 0;
  {
    auto sim = Cone::build<Config>(p);
    Cone::run(sim, p, log);
  }
  CHECK(slurp(dir / "loads.csv") == slurp(fs::path(whole_p.output_dir) / "loads.csv"));
  CHECK(slurp(dir / "breaks.csv") == slurp(fs::path(whole_p.output_dir) / "breaks.csv"));
  CHECK(!fs::exists(dir / "loads.csv.tmp"));
  CHECK(!fs::exists(dir / "breaks.csv.tmp"));
}

TEST_CASE("CsvWriter::rewrite replaces the file whole with the kept rows and appends after them") {
  const fs::path f = temp("icedem_trust_rewrite.csv");
  {
    io::CsvWriter w(f, {"t", "a"});
    for (int k = 1; k <= 5; ++k) w.row({0.1 * k, double(k)});
  }
  const auto kept = io::read_csv_rows_until(f, 0.25);
  REQUIRE(kept.size() == 2);
  {
    auto w = io::CsvWriter::rewrite(f, {"t", "a"}, kept, 0.0);
    CHECK(w.rows() == 2);
    CHECK(!fs::exists(f.string() + ".tmp"));
    CHECK(slurp(f) == "t,a\n0.1,1\n0.2,2\n");
    w.row({0.3, 7.0});
  }
  CHECK(slurp(f) == "t,a\n0.1,1\n0.2,2\n0.3,7\n");
}
