// SPDX-License-Identifier: MIT
// Host-only ordinary least-squares straight-line fit (e.g. strength against relative particle size),
// the power law y = a x^n fitted as a line in log-log (e.g. a mean ice load against speed) and the
// law y = a + b x^n of a given n (a ship's resistance in broken ice: a + b v^2 against a + c v).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace icedem::analysis {

/// Result of fitting y = slope x + intercept by least squares.
struct LinearFit {
  /// Slope, in (unit of y)/(unit of x).
  double slope = 0.0;
  /// Intercept at x = 0, in the unit of y.
  double intercept = 0.0;
  /// Coefficient of determination 1 - SS_res/SS_tot, dimensionless; 1 when y is constant
  /// (the horizontal line then fits exactly and SS_tot = 0).
  double r2 = 0.0;
};

/// Ordinary least-squares line through the points (x_i, y_i).
/// Throws std::invalid_argument when the sizes differ, fewer than 2 points are given, or all x
/// are equal (the slope is then undefined).
inline LinearFit linear_fit(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) {
    std::ostringstream msg;
    msg << "linear_fit: x and y must have the same size, got " << x.size() << " and " << y.size();
    throw std::invalid_argument(msg.str());
  }
  if (x.size() < 2) {
    std::ostringstream msg;
    msg << "linear_fit: x must hold >= 2 points, got " << x.size();
    throw std::invalid_argument(msg.str());
  }
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  // Centred sums: numerically stable where the raw-moment formula cancels (large offsets in x).
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("linear_fit: x must contain at least two distinct values");
  LinearFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (f.slope * x[i] + f.intercept);
    ss_res += r * r;
  }
  f.r2 = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
  return f;
}

/// Result of fitting y = coefficient x^exponent by least squares on ln y = ln a + n ln x.
struct PowerLawFit {
  /// a, in (unit of y) / (unit of x)^n.
  double coefficient = 0.0;
  /// n, dimensionless.
  double exponent = 0.0;
  /// Coefficient of determination of the line in log-log, dimensionless.
  double r2 = 0.0;
  /// Standard error of the exponent from the scatter about the line, dimensionless:
  /// sqrt(SS_res / (N - 2) / Sxx) in logs (ordinary least squares); NaN for N = 2 points.
  double exponent_error = 0.0;
};

/// The power law y = a x^n through the points (x_i, y_i), every x_i and y_i finite and > 0: the
/// least-squares line of ln y on ln x (linear_fit), n its slope and a = exp(intercept). It
/// minimises relative, not absolute, residuals, so each point weighs alike whatever its size.
/// Throws std::invalid_argument naming the first x_i or y_i that is not finite and positive, and
/// as linear_fit for sizes that differ, fewer than 2 points or all x equal.
inline PowerLawFit power_law_fit(const std::vector<double>& x, const std::vector<double>& y) {
  auto logs = [](const std::vector<double>& v, const char* name) {
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(std::isfinite(v[i]) && v[i] > 0.0)) {
        std::ostringstream msg;
        msg << "power_law_fit: " << name << "[" << i << "] = " << v[i]
            << " must be finite and > 0 (a power law is fitted in log-log)";
        throw std::invalid_argument(msg.str());
      }
      out.push_back(std::log(v[i]));
    }
    return out;
  };
  const auto lx = logs(x, "x"), ly = logs(y, "y");
  const auto line = linear_fit(lx, ly);
  double mx = 0.0, ss_res = 0.0, sxx = 0.0;
  for (double v : lx) mx += v;
  mx /= static_cast<double>(lx.size());
  for (std::size_t i = 0; i < lx.size(); ++i) {
    const double r = ly[i] - (line.slope * lx[i] + line.intercept);
    ss_res += r * r;
    sxx += (lx[i] - mx) * (lx[i] - mx);
  }
  const double dof = static_cast<double>(lx.size()) - 2.0;
  const double se = dof > 0 ? std::sqrt(ss_res / dof / sxx) : std::numeric_limits<double>::quiet_NaN();
  return {std::exp(line.intercept), line.slope, line.r2, se};
}

/// Result of fitting y = a + b x^n, n given, by least squares on y.
struct OffsetPowerFit {
  /// a: y at x = 0, in the unit of y.
  double offset = 0.0;
  /// b, in (unit of y) / (unit of x)^n.
  double coefficient = 0.0;
  /// n, dimensionless (given, not fitted).
  double exponent = 0.0;
  /// Coefficient of determination 1 - SS_res / SS_tot of y itself (not of its logs), dimensionless:
  /// laws of other n fitted to the same points compare by it.
  double r2 = 0.0;
};

/// The law y = a + b x^n of a given exponent n through the points (x_i, y_i), every x_i finite
/// and >= 0: the ordinary least-squares line of y on x^n (linear_fit), which minimises the
/// absolute residuals of y; a and b are linear in y, so data on such a law give them back to
/// rounding. A ship's mean resistance in broken ice is fitted as R = a + b v^2 (n = 2: the inertia
/// of the floes pushed aside, source paper sec. 3.2 and Fig. 14) beside R = a + c v (n = 1).
/// Throws std::invalid_argument naming the first x_i that is not finite and >= 0, an n that is
/// not finite and > 0, and as linear_fit for sizes that differ, fewer than 2 points or all x equal.
inline OffsetPowerFit offset_power_fit(const std::vector<double>& x, const std::vector<double>& y, double n) {
  if (!(std::isfinite(n) && n > 0.0)) {
    std::ostringstream msg;
    msg << "offset_power_fit: exponent n = " << n << " must be finite and > 0";
    throw std::invalid_argument(msg.str());
  }
  std::vector<double> xn;
  xn.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(std::isfinite(x[i]) && x[i] >= 0.0)) {
      std::ostringstream msg;
      msg << "offset_power_fit: x[" << i << "] = " << x[i] << " must be finite and >= 0";
      throw std::invalid_argument(msg.str());
    }
    xn.push_back(n == 1.0 ? x[i] : (n == 2.0 ? x[i] * x[i] : std::pow(x[i], n)));
  }
  const auto line = linear_fit(xn, y);
  return {line.intercept, line.slope, n, line.r2};
}

}  // namespace icedem::analysis
