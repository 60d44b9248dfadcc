// SPDX-License-Identifier: MIT
// The run guard: a probe that stops a run going wrong (non-finite state, energy blowing up,
// elements leaving the domain, deep overlaps, polyhedra whose cores intersect) with a message
// naming the element, the step and the likely cause, before the records and the checkpoint of
// that step are written; and keeps a record of what it saw without stopping (points dropped).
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
  /// Deepest overlap of two spheres over the smaller radius, -; of two dilated polyhedra the
  /// deepest point's over the smaller dilation radius (Health::max_overlap: at 1 one's core
  /// surface reaches the other's dilated surface, at 2 for equal radii the cores meet and the
  /// contact is lost, which trips the guard on its own). A contact law is meant for a
  /// few per cent; at 1 the smaller sphere's centre reaches the other's surface and no law
  /// holds. The one case seen above half a radius (0.51, the ship's CI smoke case in 0.13 m ice
  /// at 1 m/s) was a vice of the set-up, a free strip 0.66 r wide between the hull and the held
  /// side band, which ShipLevelIce::check now refuses; with 1.2 r the same run stays below 0.09.
  double max_overlap = 0.5;
  /// Box the live elements' centres must stay in, m (lo > hi on an axis: that axis unchecked).
  double lo[3] = {1, 1, 1}, hi[3] = {0, 0, 0};
};

/// What a Guard saw at its checks without stopping: contact points dropped beyond the K a pair
/// of a shape of several points keeps (the shallowest: each a contact force not felt, a sign
/// that K is small for the contacts the floes make, not of an unstable run). Counted at the
/// checks only, each of one step (Health::dropped_points), not summed over every step.
struct GuardRecord {
  std::uint64_t checks = 0;              ///< checks made
  int points_per_pair = 1;               ///< K of the simulation's shape
  std::uint64_t checks_with_drops = 0;   ///< checks at which some pair had more than K points
  std::uint64_t dropped_points = 0;      ///< points dropped, summed over the checks
  std::uint64_t most_dropped = 0;        ///< the most at one check
  std::uint64_t most_dropped_pairs = 0;  ///< the pairs over K at that check
  std::uint64_t most_dropped_step = 0;   ///< its step

  /// One line for a run's summary: how many checks found points dropped, and the most.
  std::string summary() const {
    std::ostringstream m;
    m << "run guard: " << checks << " checks; ";
    if (checks_with_drops == 0) {
      m << "no contact point dropped beyond K = " << points_per_pair << " per pair";
    } else {
      m << "contact points dropped beyond K = " << points_per_pair << " per pair at " << checks_with_drops
        << " of them (" << dropped_points << " in all, at most " << most_dropped << " in " << most_dropped_pairs
        << " pair(s) at step " << most_dropped_step << ")";
    }
    return m.str();
  }
};

/// Checks sim.health() and sim.energies() every `seconds` of simulated time; on a breach
/// throws GuardTrip. Points dropped beyond K do not stop the run: record() counts them. Put it
/// first among a run's probes: a trip then comes before the records and the checkpoint of its
/// step, so the last checkpoint on disk and the records written are those of a good state.
/// Cost: one reduction over the elements and one over the pairs and bonds per check, at the
/// records' interval.
struct Guard {
  double seconds;
  GuardLimits limits;

  explicit Guard(double check_every, const GuardLimits& l = {}) : seconds(check_every), limits(l) {}

  double every() const { return seconds; }
  /// What the checks so far saw without stopping (GuardRecord::summary for a summary line).
  const GuardRecord& record() const { return record_; }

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
  GuardRecord record_;

  template <class Sim>
  void check(Sim& sim, std::uint64_t step) {
    const auto h = sim.health();
    ++record_.checks;
    record_.points_per_pair = Sim::contacts_per_pair;
    if (h.dropped_points > 0) {
      ++record_.checks_with_drops;
      record_.dropped_points += h.dropped_points;
      if (h.dropped_points > record_.most_dropped) {
        record_.most_dropped = h.dropped_points;
        record_.most_dropped_pairs = h.pairs_over_k;
        record_.most_dropped_step = step;
      }
    }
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
    if (h.intersecting > 0) {
      // No contact point, so no force, between the two: they pass through each other. Before
      // the deep-overlap test, which cannot see a pair that emits nothing.
      std::ostringstream m;
      m << h.intersecting << " pair(s) of elements whose convex cores intersect, the first " << h.intersecting_i
        << " and " << h.intersecting_j
        << ": the dilation shell (r_a + r_b) no longer separates them and their contact is lost";
      trip(m.str(),
           "a contact that sank by more than r_a + r_b: a time step too large for the contact stiffness (lower "
           "dt_safety or dt) or a contact stiffness too low for the loads (raise the material's linear_stiffness; "
           "broken ice: contact_stiffness)");
    }
    if (h.max_overlap > limits.max_overlap) {
      std::ostringstream m;
      m << "elements " << h.overlap_i << " and " << h.overlap_j << " overlap by " << h.max_overlap
        << (Sim::Shape::oriented ? " of the smaller dilation radius" : " of the smaller radius") << " (allowed "
        << limits.max_overlap << ")";
      const auto xi = sim.position(h.overlap_i), xj = sim.position(h.overlap_j);
      m << ", centres at (" << double(xi.x) << ", " << double(xi.y) << ", " << double(xi.z) << ") and (" << double(xj.x)
        << ", " << double(xj.y) << ", " << double(xj.z) << ") m";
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
