// SPDX-License-Identifier: MIT
// The cone program's summary: the DEM statistics beside ISO 19906 and Ralston, the cracks and the
// breaking length, as summary.txt and the last lines of the run (program code, not installed).
#pragma once

#include <cstdio>
#include <ostream>
#include <string>

#include "icedem/analysis/design_codes.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"

namespace icedem::examples::cone {

using Scenario = scenarios::LevelIceCone;

/// Prints the DEM statistics beside ISO 19906 and Ralston; returns the run's verdict
/// (Scenario::verdict).
inline int print_summary(std::ostream& os, const Scenario::Summary& s, const Scenario::Params& p) {
  const double k = s.breaking_length / p.thickness;
  const std::string stopped = s.stopped_at > 0 ? "stopped by wall_limit at t = " + std::to_string(s.stopped_at) +
                                                     " s of t_end = " + std::to_string(p.t_end) +
                                                     " s; checkpoint saved, resume=1 continues\n"
                                               : std::string();
  char buf[3072];
  std::snprintf(
      buf, sizeof buf,
      "horizontal ice load after first contact (t >= %.3f s): mean %.4g N, std %.4g N, max %.4g N, mean of peaks "
      "%.4g N (%zu peaks)\n"
      "ISO 19906 (Croasdale): %.4g N   Ralston: %.4g N   (sigma_f = %.3g Pa, E = %.3g Pa, hr = %.3g m)\n"
      "max / ISO = %.3f, mean / ISO = %.3f, mean of peaks / ISO = %.3f\n",
      s.steady_from, s.fx.mean, s.fx.std_dev, s.fx.max, s.fx.peak_mean, s.fx.peak_count, s.iso, s.ralston,
      p.flexural_strength, p.youngs_modulus, p.rubble_height, s.fx.max / s.iso, s.fx.mean / s.iso,
      s.fx.peak_mean / s.iso);
  os << buf;
  if (s.window_s > 0)
    std::snprintf(
        buf, sizeof buf,
        "window (intact ice >= 3 Lc = %.3f m), %.3f s: mean %.4g N, max %.4g N, mean of peaks %.4g N (%zu peaks); "
        "max / ISO = %.3f, mean / ISO = %.3f\n",
        3 * s.lc, s.window_s, s.fx_window.mean, s.fx_window.max, s.fx_window.peak_mean, s.fx_window.peak_count,
        s.fx_window.max / s.iso, s.fx_window.mean / s.iso);
  else
    std::snprintf(
        buf, sizeof buf,
        "no window: the intact ice was never 3 Lc = %.3f m long after first contact (shortest %.3f m, at the end "
        "%.3f m); the loads above are those of a sheet too short to stand for level ice\n",
        3 * s.lc, s.intact_min, s.intact_end);
  os << buf;
  std::snprintf(
      buf, sizeof buf,
      "dominant frequency %.3f Hz (%s); breaking length v/f = %.3f m = %.2f h (design range K = 4-7: %.3f-%.3f Hz)\n"
      "cracks: %zu, reaching a side or the rear: %zu, longest %.3f m; load events with breaks of their own: %zu, "
      "breaking length (median) %.3f m = %.2f h\n"
      "tensile bond breaks after t = %.3f s: %zu, distance from the waterline circle: median %.3f m = %.2f h "
      "(quartiles %.3f-%.3f m)\n"
      "broken bonds %zu of %zu (%.1f %%); wall time %.1f s for %.3f s simulated (%.1f s per simulated s)\n%s",
      s.dominant_frequency, s.spectrum_of_window ? "of the window" : "after first contact", s.breaking_length, k,
      analysis::breaking_frequency(p.drift_speed, p.thickness, 7.0),
      analysis::breaking_frequency(p.drift_speed, p.thickness, 4.0), s.cracks, s.cracks_to_boundary, s.longest_crack,
      s.events, s.event_breaking_length, s.event_breaking_length / p.thickness, s.steady_from, s.tensile_breaks,
      s.break_distance_median, s.break_distance_median / p.thickness, s.break_distance_p25, s.break_distance_p75,
      s.broken, s.bonds, s.bonds ? 100.0 * double(s.broken) / double(s.bonds) : 0.0, s.wall_s, s.simulated_s,
      s.simulated_s > 0 ? s.wall_s / s.simulated_s : 0.0, stopped.c_str());
  os << buf;
  return Scenario::verdict(s);
}

}  // namespace icedem::examples::cone
