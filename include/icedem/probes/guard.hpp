// SPDX-License-Identifier: MIT
// The run guard: a probe that stops a run going wrong (non-finite state, energy blowing up,
// elements leaving the domain, deep overlaps) with a message naming the element, the step and
// the likely cause, before the records and the checkpoint of that step are written.
#pragma once

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "icedem/engine/run.hpp"

namespace icedem::probes {

/// A guard's trip: what went wrong, where and when (what() is the whole message).
struct GuardTrip : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The limits a Guard holds a run to.
struct GuardLimits {
  /// Kinetic energy at most this factor times the reference: the larger of the energy at the
  /// first check and `reference_energy` (a scenario's natural scale: its drive's 1/2 M v^2), -.
  double energy_factor = 1e3;
  double reference_energy = 0;  ///< J
  /// Deepest overlap of two spheres over the smaller radius, -. A contact law is meant for a
  /// few per cent; at 1 the smaller sphere's centre reaches the other's surface and no law
  /// holds. The one case seen above half a radius (0.51, the ship's CI smoke case in 0.13 m ice
  /// at 1 m/s) was a vice of the set-up, a free strip 0.66 r wide between the hull and the held
  /// side band, which ShipLevelIce::check now refuses; with 1.2 r the same run stays below 0.09.
  double max_overlap = 0.5;
  /// Box the live elements' centres must stay in, m (lo > hi on an axis: that axis unchecked).
  double lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
};

/// Checks sim.health() and sim.energies() every `seconds` of simulated time; on a breach
/// throws GuardTrip. Put it first among a run's probes: a trip then comes before the records
/// and the checkpoint of its step, so the last checkpoint on disk and the records written are
/// those of a good state. Cost: one reduction over the elements and one over the pairs and
/// bonds per check, at the records' interval.
struct Guard {
  double seconds;
  GuardLimits limits;

  explicit Guard(double check_every, const GuardLimits& l = {}) : seconds(check_every), limits(l) {}

  double every() const { return seconds; }

  template <class Sim>
  void start(Sim& sim, const RunClock& c) {
    check(sim, c.step);
  }
  template <class Sim>
  void sample(Sim& sim, const RunClock& c) {
    check(sim, c.step);
  }

 private:
  double reference_ = -1;

  template <class Sim>
  void check(Sim& sim, std::uint64_t step) {
    const auto h = sim.health();
    auto trip = [&](const std::string& what, const std::string& cause) {
      std::ostringstream m;
      m << "run guard at step " << step << " (t = " << double(sim.time()) << " s): " << what
        << "; likely cause: " << cause << " (dt = " << double(sim.dt()) << " s, critical "
        << double(sim.critical_time_step()) << " s, limited by " << sim.time_step_limit() << ")";
      throw GuardTrip(m.str());
    };
    const std::string step_cause =
        "a time step too large for the stiffness or the damping of the contacts or bonds (lower dt_safety or dt), "
        "or a force far outside the model's range";
    if (h.nonfinite > 0)
      trip(std::to_string(h.nonfinite) + " element(s) with a non-finite position, velocity or spin, the first " +
               std::to_string(h.first_nonfinite),
           step_cause);
    if (h.max_overlap > limits.max_overlap) {
      std::ostringstream m;
      m << "elements " << h.overlap_i << " and " << h.overlap_j << " overlap by " << h.max_overlap
        << " of the smaller radius (allowed " << limits.max_overlap << ")";
      trip(m.str(), step_cause);
    }
    for (int k = 0; k < 3; ++k) {
      if (!(limits.lo[k] <= limits.hi[k]) || h.lo[k] > h.hi[k]) continue;
      if (double(h.lo[k]) < limits.lo[k] || double(h.hi[k]) > limits.hi[k]) {
        std::ostringstream m;
        m << "an element left the domain along "
          << "xyz"[k] << ": live centres span [" << double(h.lo[k]) << ", " << double(h.hi[k]) << "] m, allowed ["
          << limits.lo[k] << ", " << limits.hi[k] << "] m (the fastest, " << h.fastest << ", at " << double(h.max_speed)
          << " m/s)";
        trip(m.str(), "an element thrown out by an unstable contact (see dt), or a domain smaller than the run needs");
      }
    }
    const auto e = sim.energies();
    const double kinetic = double(e.kinetic_translation + e.kinetic_rotation);
    if (reference_ < 0) reference_ = std::max(kinetic, limits.reference_energy);
    if (reference_ > 0 && kinetic > limits.energy_factor * reference_) {
      std::ostringstream m;
      m << "the kinetic energy " << kinetic << " J is " << kinetic / reference_ << " times its reference " << reference_
        << " J (allowed " << limits.energy_factor << "); the fastest element, " << h.fastest << ", at "
        << double(h.max_speed) << " m/s";
      trip(m.str(), step_cause);
    }
  }
};

}  // namespace icedem::probes
