// SPDX-License-Identifier: MIT
// Host-only summary statistics of a load record: moments, extremes and peaks over a threshold.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace icedem::analysis {

/// Summary of a sampled load record; every quantity is in the unit of the samples (e.g. N).
struct LoadStatistics {
  /// Arithmetic mean.
  double mean = 0.0;
  /// Population standard deviation, sqrt(sum (x - mean)^2 / n).
  double std_dev = 0.0;
  /// Smallest sample.
  double min = 0.0;
  /// Largest sample.
  double max = 0.0;
  /// Peak threshold mean + k std_dev used for the peak count.
  double threshold = 0.0;
  /// Number of peaks (see load_statistics for the definition).
  std::size_t peak_count = 0;
  /// Mean of the peak values; NaN when peak_count is 0.
  double peak_mean = std::numeric_limits<double>::quiet_NaN();
};

/// Indices of the peaks of x (definition at load_statistics): the largest sample of each run
/// strictly above `mean`, where it exceeds `threshold` and is neither the first nor the last sample.
inline std::vector<std::size_t> peak_indices(const std::vector<double>& x, double mean, double threshold) {
  std::vector<std::size_t> out;
  const std::size_t n = x.size();
  std::size_t i = 0;
  while (i < n) {
    if (!(x[i] > mean)) {
      ++i;
      continue;
    }
    std::size_t best = i;  // largest sample of this excursion above the mean
    for (; i < n && x[i] > mean; ++i) {
      if (x[i] > x[best]) best = i;
    }
    if (x[best] > threshold && best != 0 && best != n - 1) out.push_back(best);
  }
  return out;
}

/// Mean, population standard deviation, extremes and peaks of the record x.
///
/// Peak definition (one peak per load event, as in ice-load peak statistics where each
/// failure event is counted once): an *excursion* is a maximal run of consecutive samples
/// strictly above the mean, so two excursions are always separated by a down-crossing of the
/// mean. The largest sample of each excursion (its first occurrence on a plateau) is a peak when
///   - it is strictly greater than mean + k std_dev, and
///   - it is neither the first nor the last sample of the record (there it cannot be confirmed
///     as a local maximum, because the signal outside the record is unknown).
/// Throws std::invalid_argument when x is empty or k is negative or not finite.
inline LoadStatistics load_statistics(const std::vector<double>& x, double k = 1.0) {
  if (x.empty()) throw std::invalid_argument("load_statistics: x must be non-empty, got 0 samples");
  if (!(std::isfinite(k) && k >= 0.0)) {
    std::ostringstream msg;
    msg << "load_statistics: k must be finite and >= 0 (threshold in standard deviations), got " << k;
    throw std::invalid_argument(msg.str());
  }
  const std::size_t n = x.size();
  const double count = static_cast<double>(n);
  LoadStatistics s;
  double sum = 0.0;
  s.min = s.max = x[0];
  for (double v : x) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / count;
  // Second pass: a corrected two-pass algorithm (Chan, Golub & LeVeque 1983, Am. Stat. 37(3)) —
  // the residual sum fixes the rounding of the first mean, and the variance of deviations avoids
  // the cancellation of sum(x^2) - n mean^2 on records with a large mean load.
  double dev_sum = 0.0, dev_sq = 0.0;
  for (double v : x) {
    dev_sum += v - s.mean;
    dev_sq += (v - s.mean) * (v - s.mean);
  }
  s.mean += dev_sum / count;
  s.std_dev = std::sqrt(std::max(0.0, dev_sq / count - (dev_sum / count) * (dev_sum / count)));
  s.threshold = s.mean + k * s.std_dev;

  double peak_sum = 0.0;
  for (const std::size_t p : peak_indices(x, s.mean, s.threshold)) {
    ++s.peak_count;
    peak_sum += x[p];
  }
  if (s.peak_count > 0) s.peak_mean = peak_sum / static_cast<double>(s.peak_count);
  return s;
}

/// The q-quantile of x by linear interpolation between order statistics (Hyndman & Fan 1996,
/// definition 7, the default of R and NumPy): with x sorted, position h = (n - 1) q,
/// x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]). Throws std::invalid_argument for an
/// empty x or q outside [0, 1].
inline double quantile(std::vector<double> x, double q) {
  if (x.empty()) throw std::invalid_argument("quantile: x must be non-empty, got 0 samples");
  if (!(q >= 0.0 && q <= 1.0)) {
    std::ostringstream msg;
    msg << "quantile: q must be in [0, 1], got " << q;
    throw std::invalid_argument(msg.str());
  }
  std::sort(x.begin(), x.end());
  const double h = static_cast<double>(x.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}

}  // namespace icedem::analysis
