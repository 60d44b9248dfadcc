// SPDX-License-Identifier: MIT
// Host-only spectral analysis of load records: FFT, Welch power spectral density, dominant frequency.
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "icedem/math/constants.hpp"

namespace icedem::analysis {

/// Taper applied to each Welch segment before its FFT.
enum class Window {
  hann,         ///< periodic (DFT-even) Hann, 0.5 - 0.5 cos(2 pi n / N); the default
  hamming,      ///< periodic Hamming, 0.54 - 0.46 cos(2 pi n / N)
  rectangular,  ///< no taper (boxcar)
};

/// Lower-case name of a window ("hann", "hamming", "rectangular"), for reports.
inline std::string window_name(Window w) {
  switch (w) {
    case Window::hann:
      return "hann";
    case Window::hamming:
      return "hamming";
    case Window::rectangular:
      return "rectangular";
  }
  return "unknown";
}

/// Settings of a Welch estimate; an aggregate so callers write `{.segment_length = 1024}`.
struct WelchParams {
  /// Samples per segment (>= 8 and <= signal length); any length works, powers of two are fastest.
  std::size_t segment_length = 256;
  /// Fraction of a segment shared with the next one, in [0, 1); the overlap in samples is
  /// floor(overlap * segment_length), so the hop is never zero.
  double overlap = 0.5;
  /// Taper applied to every segment after its mean is removed.
  Window window = Window::hann;
};

/// One-sided power spectral density estimate and the settings that produced it.
struct Psd {
  /// Bin frequencies k fs / N, k = 0 .. floor(N/2), in Hz.
  std::vector<double> frequency;
  /// One-sided density at each bin, in (signal unit)^2/Hz; its integral over frequency is the variance.
  std::vector<double> psd;
  /// Name of the window used (see window_name).
  std::string window;
  /// Segment length N, in samples.
  std::size_t segment_length = 0;
  /// Requested overlap fraction, dimensionless.
  double overlap = 0.0;
  /// Overlap actually used, in samples (floor(overlap N)).
  std::size_t overlap_samples = 0;
  /// Number of segments averaged.
  std::size_t segment_count = 0;
  /// Sampling rate fs, in Hz.
  double sampling_rate = 0.0;
  /// Bin spacing fs / N, in Hz.
  double resolution = 0.0;
};

}  // namespace icedem::analysis

namespace icedem::detail {

/// Throws std::invalid_argument "<where>: <param> must be <range>, got <value>" when `ok` is false.
inline void spectrum_require(bool ok, const char* where, const char* param, const std::string& range, double got) {
  if (ok) return;
  std::ostringstream msg;
  msg << where << ": " << param << " must be " << range << ", got " << got;
  throw std::invalid_argument(msg.str());
}

/// The largest prime factor of n (n >= 1; 1 for n = 1).
inline std::size_t largest_prime_factor(std::size_t n) {
  std::size_t largest = 1;
  for (std::size_t p = 2; p * p <= n; ++p)
    for (; n % p == 0; n /= p) largest = p;
  return n > 1 ? n : largest;
}

/// Forward DFT by Eigen's FFT module (kissfft: radix 2, 3, 4, 5 butterflies, O(N log N) when N
/// has only small prime factors), unscaled.
inline void fft_eigen(std::vector<std::complex<double>>& a) {
  Eigen::FFT<double> engine;
  std::vector<std::complex<double>> out;
  engine.fwd(out, a);
  a = std::move(out);
}

/// Forward DFT of any length by Bluestein's chirp-z algorithm (Bluestein 1970, IEEE Trans.
/// Audio Electroacoust. 18(4)): X_k = conj(c_k) sum_n (x_n conj(c_n)) c_{k-n} with
/// c_m = exp(i pi m^2 / N), a convolution of power-of-two length evaluated with Eigen's FFT.
/// kissfft treats a prime factor p by an O(p^2) butterfly, so a record of prime length needs this.
inline void fft_bluestein(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  std::size_t m = 1;
  while (m < 2 * n - 1) m <<= 1;
  // Chirp exp(-i pi k^2 / n). k^2 is reduced modulo 2n in integers first: the phase is periodic
  // in 2n, and reducing before the floating-point multiply keeps the angle accurate for large k.
  std::vector<std::complex<double>> chirp(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t k2 = (k * k) % (2 * n);
    const double angle = -math::pi<double> * static_cast<double>(k2) / static_cast<double>(n);
    chirp[k] = std::complex<double>(std::cos(angle), std::sin(angle));
  }
  std::vector<std::complex<double>> u(m), v(m), uf, vf;
  for (std::size_t k = 0; k < n; ++k) u[k] = a[k] * chirp[k];
  v[0] = std::conj(chirp[0]);
  for (std::size_t k = 1; k < n; ++k) v[k] = v[m - k] = std::conj(chirp[k]);
  Eigen::FFT<double> engine;
  engine.fwd(uf, u);
  engine.fwd(vf, v);
  for (std::size_t k = 0; k < m; ++k) uf[k] *= vf[k];
  engine.inv(u, uf);  // scaled by 1 / m
  for (std::size_t k = 0; k < n; ++k) a[k] = u[k] * chirp[k];
}

}  // namespace icedem::detail

namespace icedem::analysis {

/// In-place forward DFT, X_k = sum_{n} x_n exp(-2 pi i k n / N), of any length N (unscaled),
/// O(N log N): Eigen's FFT when N's prime factors are at most 5, Bluestein's chirp-z on it otherwise.
inline void fft(std::vector<std::complex<double>>& a) {
  if (a.size() <= 1) return;
  if (detail::largest_prime_factor(a.size()) <= 5) {
    detail::fft_eigen(a);
  } else {
    detail::fft_bluestein(a);
  }
}

/// Window coefficients w_n, n = 0 .. n-1 (periodic form, the usual choice for spectral estimation).
inline std::vector<double> window_coefficients(Window w, std::size_t n) {
  std::vector<double> c(n, 1.0);
  const double two_pi_over_n = 2.0 * math::pi<double> / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double cosine = std::cos(two_pi_over_n * static_cast<double>(i));
    if (w == Window::hann) c[i] = 0.5 - 0.5 * cosine;
    if (w == Window::hamming) c[i] = 0.54 - 0.46 * cosine;
  }
  return c;
}

/// Welch's averaged-periodogram estimate of the one-sided power spectral density of x, in
/// (unit of x)^2/Hz (Welch 1967, IEEE Trans. Audio Electroacoust. 15(2)).
///
/// Each segment has its own mean removed, is tapered and transformed; the periodograms
/// |X_k|^2 / (fs sum w_n^2) are averaged over segments and doubled at every bin except DC and
/// (for even N) Nyquist, so that sum(psd) * resolution equals the mean windowed variance of the
/// segments (Parseval). Samples after the last full segment are not used.
/// Throws std::invalid_argument for sampling_rate <= 0, segment_length outside [8, x.size()] or
/// overlap outside [0, 1).
inline Psd welch_psd(const std::vector<double>& x, double sampling_rate, const WelchParams& params = {}) {
  constexpr const char* where = "welch_psd";
  detail::spectrum_require(std::isfinite(sampling_rate) && sampling_rate > 0.0, where, "sampling_rate",
                           "finite and > 0 Hz", sampling_rate);
  const std::size_t n = params.segment_length;
  detail::spectrum_require(n >= 8 && n <= x.size(), where, "segment_length",
                           "in [8, signal length = " + std::to_string(x.size()) + "] samples", static_cast<double>(n));
  detail::spectrum_require(params.overlap >= 0.0 && params.overlap < 1.0, where, "overlap", "in [0, 1)",
                           params.overlap);

  const auto noverlap = static_cast<std::size_t>(std::floor(params.overlap * static_cast<double>(n)));
  const std::size_t hop = n - noverlap;  // >= 1 because overlap < 1
  const std::size_t segments = (x.size() - n) / hop + 1;
  const std::vector<double> w = window_coefficients(params.window, n);
  double window_power = 0.0;  // sum w_n^2, the window's energy, for density scaling
  for (double wi : w) window_power += wi * wi;

  const std::size_t bins = n / 2 + 1;
  std::vector<double> acc(bins, 0.0);
  std::vector<std::complex<double>> buf(n);
  for (std::size_t s = 0; s < segments; ++s) {
    const std::size_t first = s * hop;
    double mean = 0.0;
    for (std::size_t i = 0; i < n; ++i) mean += x[first + i];
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) buf[i] = std::complex<double>((x[first + i] - mean) * w[i], 0.0);
    fft(buf);
    for (std::size_t k = 0; k < bins; ++k) acc[k] += std::norm(buf[k]);
  }

  Psd out;
  out.window = window_name(params.window);
  out.segment_length = n;
  out.overlap = params.overlap;
  out.overlap_samples = noverlap;
  out.segment_count = segments;
  out.sampling_rate = sampling_rate;
  out.resolution = sampling_rate / static_cast<double>(n);
  out.frequency.resize(bins);
  out.psd.resize(bins);
  const double scale = 1.0 / (sampling_rate * window_power * static_cast<double>(segments));
  for (std::size_t k = 0; k < bins; ++k) {
    out.frequency[k] = out.resolution * static_cast<double>(k);
    // Fold negative frequencies onto positive ones: for real x, |X_k| = |X_{N-k}|. DC and the
    // Nyquist bin (present only for even N) have no mirror image and are not doubled.
    const bool unpaired = k == 0 || (n % 2 == 0 && k == n / 2);
    out.psd[k] = acc[k] * scale * (unpaired ? 1.0 : 2.0);
  }
  return out;
}

/// Frequency of the largest PSD value at or above f_min, in Hz, refined by fitting a parabola
/// through the peak bin and its two neighbours, vertex offset 0.5 (a - c) / (a - 2b + c) bins.
/// The parabola is fitted to the logarithms of the three values (quadratic interpolation on a dB
/// scale; J. O. Smith, "Spectral Audio Signal Processing", 2011, "Quadratic Interpolation of
/// Spectral Peaks"): it is exact for a Gaussian lobe, and for a pure tone under a Hann or Hamming
/// window it is biased by < 0.02 bin, against 0.12-0.14 bin for a parabola through the linear
/// values. Linear values are used when a value is not positive. The refinement is skipped at the
/// ends of the spectrum or when the bin is not a strict local maximum.
/// Throws std::invalid_argument when the PSD is empty or inconsistent, or when no bin lies at or
/// above f_min.
inline double dominant_frequency(const Psd& p, double f_min = 0.0) {
  constexpr const char* where = "dominant_frequency";
  detail::spectrum_require(!p.psd.empty() && p.psd.size() == p.frequency.size(), where, "psd",
                           "non-empty with as many values as frequencies", static_cast<double>(p.psd.size()));
  const double f_max = p.frequency.back();
  detail::spectrum_require(f_min <= f_max, where, "f_min", "<= the highest frequency " + std::to_string(f_max) + " Hz",
                           f_min);
  std::size_t best = p.psd.size();
  for (std::size_t k = 0; k < p.psd.size(); ++k) {
    if (p.frequency[k] < f_min) continue;
    if (best == p.psd.size() || p.psd[k] > p.psd[best]) best = k;
  }
  const double f = p.frequency[best];
  if (best == 0 || best + 1 >= p.psd.size()) return f;
  double a = p.psd[best - 1], b = p.psd[best], c = p.psd[best + 1];
  if (!(b > a && b > c)) return f;
  if (a > 0.0 && c > 0.0) {  // b > a, c, so b > 0 too
    a = std::log(a);
    b = std::log(b);
    c = std::log(c);
  }
  const double curvature = a - 2.0 * b + c;
  if (!(curvature < 0.0)) return f;
  const double offset = 0.5 * (a - c) / curvature;  // in bins, within (-0.5, 0.5) for a local maximum
  const double df = p.frequency[best + 1] - p.frequency[best];
  return f + offset * df;
}

}  // namespace icedem::analysis
