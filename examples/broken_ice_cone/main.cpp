// SPDX-License-Identifier: MIT
// Broken ice (Voronoi floes as dilated polyhedra) drifting in a current against a conical leg.
// usage: broken_ice_cone [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/io/file.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"

using namespace icedem;
// The contact law of the polyhedron shape's own tests (tests/physics/test_polyhedron_shape.cpp); the
// backend of the other examples (examples/bonded_ice_config.hpp: OpenMP where built, else Serial).
using Config = Policies<shapes::DilatedPolyhedron<double>, contact::LinearSpringDashpot<double>, bonds::NoBond<double>,
                        integrators::RigidBodyVerlet, examples::Backend>;
using Scenario = scenarios::BrokenIceCone;

/// The load statistics and the guard's count of contact points dropped beyond K; returns 0 for
/// a physical run (the floes met the cone and pushed it in +x).
static int print_summary(std::ostream& os, const Scenario::Summary& s) {
  char b[512];
  std::snprintf(b, sizeof b,
                "%zu floes; first contact at t = %.4g s; after it (%zu samples): Fx mean %.4g N, max %.4g N; "
                "Fz mean %.4g N, max %.4g N; wall time %.1f s\n",
                s.floes, s.first_contact, s.samples, s.mean_fx, s.max_fx, s.mean_fz, s.max_fz, s.wall_s);
  os << b << s.guard.summary() << '\n';
  return s.first_contact >= 0 && s.mean_fx > 0 ? 0 : 1;
}

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  auto sim = Scenario::build<Config>(*parsed);
  const auto summary = Scenario::run(sim, *parsed);
  io::write_file_atomically(std::filesystem::path(parsed->output_dir) / "summary.txt",
                            [&](std::ostream& os) { print_summary(os, summary); });
  std::cout << "outputs in " << parsed->output_dir << ": loads.csv, summary.txt, params.cfg"
            << (parsed->frame_every > 0 ? ", vtk/*.pvd" : "") << '\n';
  return print_summary(std::cout, summary);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
