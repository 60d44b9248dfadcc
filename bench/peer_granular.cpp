// SPDX-License-Identifier: MIT
// Peer comparison, problem A: the granular settle of shared/peers (common/gen.py,
// lammps/in.granular, liggghts/in.granular, yade/granular.py): the same initial state, contact
// law constants, walls, time step and step count as the peers. Serial and OpenMP in one program.
//
// usage: peer_granular [N=4000] [steps=2000] [serial|omp] [skin_m=0.002]
//        peer_granular --write-data N out.data     (gen.py's LAMMPS data file, byte for byte)
//        peer_granular --dump N                    (the initial state at full precision)
//   prints one RESULT line like the peers' (stepping wall seconds, particle-steps/s, contacts)
//   and a DETAIL line; OMP_NUM_THREADS sets the OpenMP threads.
//
// Problem (shared/peers/README.md, "A. Granular settle"):
//   - N = 4 nz^3 spheres (nz = round((N/4)^(1/3))), d = 0.01 m, rho = 2500 kg/m^3, on a simple
//     cubic grid of spacing s = 1.01 d, nx = ny = 2 nz columns by nz layers, a lateral jitter of
//     +-0.004 d and velocities +-0.05 m/s per component, all drawn from Python's
//     random.Random(12345) in gen.granular()'s order (ported below: MT19937 seeded by
//     init_by_array({12345}), random() = 53-bit (a >> 5, b >> 6), uniform(a, b) = a + (b-a) random()),
//     so the doubles are gen.granular()'s exactly (bench/peer/check_gen_a.sh checks it).
//   - walls x = 0, Lx, y = 0, Ly and a floor z = 0 (Lx = Ly = nx s): geometry::box_walls, open at
//     the top, 2 H high (the peers' walls are infinite planes; nothing gets above H here).
//   - E = 1e8 Pa, nu = 0.3, friction 0.5, restitution 0.5, rolling resistance 0, g = 9.81 m/s^2
//     down, dt = 1e-5 s, no water, no local damping; walls of the same material (E* and G* of
//     sphere-wall = those of sphere-sphere, as LAMMPS wall/gran and LIGGGHTS wall/gran).
//   - Law: contact::HertzMindlin (Hertz normal, Tsuji-form damping d^(1/4) with the constant
//     solved for e = 0.5 exactly; Mindlin kt = 8 G* sqrt(R* d) with the same reduced damping;
//     Coulomb limit). LAMMPS: hertz/material + damping tsuji (Tsuji's polynomial fit for the
//     constant) + mindlin NULL 1.0 0.5; LIGGGHTS: hertz + tangential history.
//   - Verlet skin 0.002 m, as both LAMMPS and LIGGGHTS (`neighbor 0.002 bin`); icedem's own
//     default would be 0.2 r = 0.001 m (4th argument 0 selects it).
//   - Timing: one first step (set-up: neighbour tables, as LAMMPS `run 0` / LIGGGHTS `run 1` /
//     Yade `O.run(1)`) untimed, then `steps` timed steps: the stepping only.
//   - At the end: sphere-sphere contacts = candidate pairs with |xi - xj| < ri + rj (LAMMPS's
//     compute contact/atom counts the same, twice: its "contact ends"); sphere-wall contacts =
//     spheres within r of a wall plane; kinetic energy (translation, as LAMMPS's `ke`, and rotation).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <type_traits>
#include <vector>

#include "icedem/geometry/generators.hpp"
#include "icedem/icedem.hpp"
#include "pass_split.hpp"
#if defined(ICEDEM_HAVE_OMP)
#include <omp.h>

#include "icedem/backends/omp.hpp"
#endif

namespace icedem::bench {

/// gen.py constants of problem A.
struct PeerA {
  static constexpr double d = 0.01, r = d / 2, density = 2500.0, youngs = 1e8, poisson = 0.3, friction = 0.5,
                          restitution = 0.5, g = 9.81, dt = 1e-5;
};

/// Python's random.Random(seed) for a seed below 2^32: MT19937 with init_by_array({seed}),
/// random() and uniform() as CPython's _randommodule.c and random.py compute them.
class PyRandom {
 public:
  explicit PyRandom(std::uint32_t seed) {
    init_genrand(19650218u);
    const std::uint32_t key[1] = {seed};
    const int key_length = 1;
    int i = 1, j = 0;
    for (int k = std::max(n, key_length); k; --k) {
      mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1664525u)) + key[j] + std::uint32_t(j);
      ++i;
      ++j;
      if (i >= n) {
        mt_[0] = mt_[n - 1];
        i = 1;
      }
      if (j >= key_length) j = 0;
    }
    for (int k = n - 1; k; --k) {
      mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1566083941u)) - std::uint32_t(i);
      ++i;
      if (i >= n) {
        mt_[0] = mt_[n - 1];
        i = 1;
      }
    }
    mt_[0] = 0x80000000u;
  }
  /// random.random(): [0, 1) with 53 random bits.
  double random() {
    const std::uint32_t a = next() >> 5, b = next() >> 6;
    return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0);
  }
  /// random.uniform(a, b) = a + (b - a) * random().
  double uniform(double a, double b) { return a + (b - a) * random(); }

 private:
  static constexpr int n = 624, m = 397;
  std::array<std::uint32_t, n> mt_{};
  int mti_ = n + 1;

  void init_genrand(std::uint32_t s) {
    mt_[0] = s;
    for (mti_ = 1; mti_ < n; ++mti_)
      mt_[mti_] = 1812433253u * (mt_[mti_ - 1] ^ (mt_[mti_ - 1] >> 30)) + std::uint32_t(mti_);
  }
  std::uint32_t next() {
    static constexpr std::uint32_t upper = 0x80000000u, lower = 0x7fffffffu, matrix_a = 0x9908b0dfu;
    if (mti_ >= n) {
      int kk = 0;
      for (; kk < n - m; ++kk) {
        const std::uint32_t y = (mt_[kk] & upper) | (mt_[kk + 1] & lower);
        mt_[kk] = mt_[kk + m] ^ (y >> 1) ^ ((y & 1u) ? matrix_a : 0u);
      }
      for (; kk < n - 1; ++kk) {
        const std::uint32_t y = (mt_[kk] & upper) | (mt_[kk + 1] & lower);
        mt_[kk] = mt_[kk + (m - n)] ^ (y >> 1) ^ ((y & 1u) ? matrix_a : 0u);
      }
      const std::uint32_t y = (mt_[n - 1] & upper) | (mt_[0] & lower);
      mt_[n - 1] = mt_[m - 1] ^ (y >> 1) ^ ((y & 1u) ? matrix_a : 0u);
      mti_ = 0;
    }
    std::uint32_t y = mt_[mti_++];
    y ^= (y >> 11);
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= (y >> 18);
    return y;
  }
};

/// gen.granular(N): positions and velocities in gen.py's order, the box Lx, Ly and column height H.
struct Column {
  std::vector<std::array<double, 6>> p;  // x, y, z, vx, vy, vz
  double lx = 0, ly = 0, h = 0;
};

inline Column granular_column(std::size_t n_target) {
  // Python's round() is round-half-even; (N/4)^(1/3) is never a half here for N = 4 nz^3.
  const int nz = std::max(1, int(std::nearbyint(std::pow(double(n_target) / 4.0, 1.0 / 3.0))));
  const int nx = 2 * nz, ny = 2 * nz;
  const double D = PeerA::d, s = 1.01 * D;
  PyRandom rng(12345);
  Column c;
  c.p.reserve(std::size_t(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        // The same operations in the same order as gen.py; x86-64 without -march has no FMA to
        // contract them into (bench/peer/check_gen_a.sh compares the doubles).
        const double x = (i + 0.5) * s + rng.uniform(-0.004, 0.004) * D;
        const double y = (j + 0.5) * s + rng.uniform(-0.004, 0.004) * D;
        const double z = (k + 0.5) * s;
        const double vx = rng.uniform(-0.05, 0.05), vy = rng.uniform(-0.05, 0.05), vz = rng.uniform(-0.05, 0.05);
        c.p.push_back({x, y, z, vx, vy, vz});
      }
  c.lx = nx * s;
  c.ly = ny * s;
  c.h = nz * s;
  return c;
}

/// gen.write_lammps_data(fname, N), the same text.
inline bool write_lammps_data(const char* fname, const Column& c) {
  FILE* f = std::fopen(fname, "w");
  if (!f) return false;
  const std::size_t n = c.p.size();
  std::fprintf(f, "granular settle, N=%zu\n\n%zu atoms\n1 atom types\n\n", n, n);
  std::fprintf(f, "%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\n", -0.001, c.lx + 0.001, -0.001,
               c.ly + 0.001, -0.001, 2.0 * c.h + 0.05);
  std::fprintf(f, "Atoms\n\n");
  for (std::size_t i = 0; i < n; ++i)
    std::fprintf(f, "%zu 1 %.6g %.6g %.9g %.9g %.9g\n", i + 1, PeerA::d, PeerA::density, c.p[i][0], c.p[i][1],
                 c.p[i][2]);
  std::fprintf(f, "\nVelocities\n\n");
  for (std::size_t i = 0; i < n; ++i)
    std::fprintf(f, "%zu %.9g %.9g %.9g 0 0 0\n", i + 1, c.p[i][3], c.p[i][4], c.p[i][5]);
  return std::fclose(f) == 0;
}

struct SettleResult {
  std::string backend;
  int threads = 1;
  std::size_t n = 0, contacts = 0, wall_contacts = 0;
  int steps = 0;
  double skin = 0, setup_s = 0, step_s = 0, step_cpu_s = 0;
  double ke_translation = 0, ke_rotation = 0, z_max = 0;
  std::uint64_t rebuilds = 0;
  std::size_t pairs = 0;
  PassSplit split;  // a further, shorter run timed pass by pass (after the figures above)
};

template <class Backend>
SettleResult run_settle(std::size_t n_target, int steps, double skin) {
  using Config = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::NoBond<double>,
                          integrators::VelocityVerlet, Backend>;
  const auto t_setup = std::chrono::steady_clock::now();
  const Column col = granular_column(n_target);

  Settings<double> s;
  s.dt = PeerA::dt;
  s.skin = skin;
  s.gravity = {0, 0, -PeerA::g};
  Simulation<Config> sim(s);
  contact::Material grain{"peer_a_sphere", PeerA::density,  PeerA::youngs,
                          PeerA::poisson,  PeerA::friction, PeerA::restitution};
  contact::Material wall = grain;
  wall.name = "peer_a_wall";
  const unsigned mg = sim.add_material(grain), mw = sim.add_material(wall);
  for (const auto& p : col.p) sim.add_element({p[0], p[1], p[2]}, PeerA::r, mg, {p[3], p[4], p[5]});
  sim.add_wall(geometry::box_walls({0, 0, 0}, {col.lx, col.ly, 2 * col.h}, false), mw);
  sim.initialize();
  sim.step();  // the first step is set-up for the peers too (neighbour tables)
  Backend::synchronize();

  SettleResult res;
  res.backend = Backend::name;
#if defined(ICEDEM_HAVE_OMP)
  if constexpr (std::is_same_v<Backend, backends::Omp>) res.threads = omp_get_max_threads();
#endif
  res.n = sim.size();
  res.steps = steps;
  res.skin = skin;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  res.setup_s = std::chrono::duration<double>(t0 - t_setup).count();
  sim.run(std::uint64_t(steps));
  Backend::synchronize();
  res.step_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.step_cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;

  const auto st = sim.state();
  for (const auto& [i, j] : sim.contact_pairs()) {
    const double rr = st.radius[i] + st.radius[j];
    if (math::norm2(st.x[i] - st.x[j]) < rr * rr) ++res.contacts;
  }
  for (std::size_t k = 0; k < st.x.size(); ++k) {
    const auto& x = st.x[k];
    const double r = st.radius[k];
    res.wall_contacts += (x.x < r) + (x.x > col.lx - r) + (x.y < r) + (x.y > col.ly - r) + (x.z < r);
    res.z_max = std::max(res.z_max, x.z);
  }
  const auto e = sim.energies();
  res.ke_translation = e.kinetic_translation;
  res.ke_rotation = e.kinetic_rotation;
  res.rebuilds = sim.rebuild_count();
  res.pairs = sim.pair_count();
  res.split = time_split(sim, steps, 200);
  return res;
}

inline void print_result(const SettleResult& r) {
  std::printf(
      "RESULT peer=icedem problem=granular backend=%s N=%zu threads=%d steps=%d setup_s=%.3f step_s=%.4f "
      "particle_steps_per_s=%.4g contacts=%zu contact_ends=%zu contacts_per_sphere=%.4f wall_contacts=%zu "
      "ke_J=%.6g\n",
      r.backend.c_str(), r.n, r.threads, r.steps, r.setup_s, r.step_s, double(r.n) * r.steps / r.step_s, r.contacts,
      2 * r.contacts, double(r.contacts) / double(r.n), r.wall_contacts, r.ke_translation);
  std::printf("DETAIL step_cpu_s=%.4f ke_rotation_J=%.6g skin_m=%.4g rebuilds=%llu candidate_pairs=%zu z_max_m=%.5f\n",
              r.step_cpu_s, r.ke_rotation, r.skin, static_cast<unsigned long long>(r.rebuilds), r.pairs, r.z_max);
  print_pass_split(r.split);
  std::fflush(stdout);
}

}  // namespace icedem::bench

int main(int argc, char** argv) {
  namespace b = icedem::bench;
  const std::string first = argc > 1 ? argv[1] : "";
  if (first == "--write-data" || first == "--dump") {
    if (argc < 3 || (first == "--write-data" && argc < 4)) {
      std::fprintf(stderr, "usage: peer_granular --write-data N out.data | --dump N\n");
      return 2;
    }
    const b::Column c = b::granular_column(std::strtoull(argv[2], nullptr, 10));
    if (first == "--dump") {
      std::printf("N=%zu Lx=%.17g Ly=%.17g H=%.17g\n", c.p.size(), c.lx, c.ly, c.h);
      for (const auto& p : c.p)
        std::printf("%.17g %.17g %.17g %.17g %.17g %.17g\n", p[0], p[1], p[2], p[3], p[4], p[5]);
      return 0;
    }
    if (!b::write_lammps_data(argv[3], c)) {
      std::fprintf(stderr, "cannot write %s\n", argv[3]);
      return 1;
    }
    std::printf("N=%zu Lx=%.9g Ly=%.9g H=%.9g\n", c.p.size(), c.lx, c.ly, c.h);
    return 0;
  }
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 4000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const std::string backend = argc > 3 ? argv[3] : "serial";
  const double skin = argc > 4 ? std::strtod(argv[4], nullptr) : 0.002;
  if (n == 0 || steps < 0 || !(skin >= 0)) {
    std::fprintf(stderr, "usage: peer_granular [N=4000] [steps=2000] [serial|omp] [skin_m=0.002]\n");
    return 2;
  }
  b::SettleResult r;
  if (backend == "serial") {
    r = b::run_settle<icedem::backends::Serial>(n, steps, skin);
#if defined(ICEDEM_HAVE_OMP)
  } else if (backend == "omp") {
    r = b::run_settle<icedem::backends::Omp>(n, steps, skin);
#endif
  } else {
    std::fprintf(stderr, "unknown backend '%s' (serial%s)\n", backend.c_str(),
#if defined(ICEDEM_HAVE_OMP)
                 ", omp"
#else
                 "; omp needs ICEDEM_HAVE_OMP"
#endif
    );
    return 2;
  }
  b::print_result(r);
  return 0;
}
