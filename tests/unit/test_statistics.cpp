// SPDX-License-Identifier: MIT
// Load statistics, linear and power-law fits on sequences whose answers are known by hand.
#include "support/doctest_config.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "icedem/analysis/fit.hpp"
#include "icedem/analysis/statistics.hpp"
#include "icedem/math/constants.hpp"

namespace an = icedem::analysis;

TEST_CASE("load_statistics: moments and extremes of 1..5") {
  // mean 3, population variance (4 + 1 + 0 + 1 + 4) / 5 = 2.
  const auto s = an::load_statistics({1.0, 2.0, 3.0, 4.0, 5.0});
  CHECK(s.mean == doctest::Approx(3.0).epsilon(1e-15).scale(0));
  CHECK(s.std_dev == doctest::Approx(std::sqrt(2.0)).epsilon(1e-15).scale(0));
  CHECK(s.min == 1.0);
  CHECK(s.max == 5.0);
  // The only excursion above 3 is {4, 5}; its maximum 5 is the last sample, so it is not a peak.
  CHECK(s.peak_count == 0);
  CHECK(std::isnan(s.peak_mean));
}

TEST_CASE("load_statistics: a large mean does not spoil the standard deviation") {
  // Same deviations as 1..5 on a 1e9 offset; sum(x^2) - n mean^2 would lose every digit here.
  const auto s = an::load_statistics({1e9 + 1, 1e9 + 2, 1e9 + 3, 1e9 + 4, 1e9 + 5});
  CHECK(s.mean == doctest::Approx(1e9 + 3).epsilon(1e-15));
  CHECK(s.std_dev == doctest::Approx(std::sqrt(2.0)).epsilon(1e-9).scale(0));
}

TEST_CASE("load_statistics: peaks are one per excursion above the mean, over mean + k std") {
  // {-1, 2, -1, 2, -1, 2, -1}: mean 2/7, variance 16/7 - 4/49 = 108/49, std 1.4846;
  // threshold (k = 1) 0.2857 + 1.4846 = 1.770 < 2, so the three interior 2's are peaks.
  const auto a = an::load_statistics({-1.0, 2.0, -1.0, 2.0, -1.0, 2.0, -1.0});
  CHECK(a.mean == doctest::Approx(2.0 / 7.0).epsilon(1e-15).scale(0));
  CHECK(a.std_dev == doctest::Approx(std::sqrt(108.0 / 49.0)).epsilon(1e-15).scale(0));
  CHECK(a.threshold == doctest::Approx(2.0 / 7.0 + std::sqrt(108.0 / 49.0)).epsilon(1e-15).scale(0));
  CHECK(a.peak_count == 3);
  CHECK(a.peak_mean == doctest::Approx(2.0).epsilon(1e-15).scale(0));

  // {0, 3, 2, 4, 0, 0, 0, 0}: mean 9/8, so {3, 2, 4} is one excursion (no down-crossing between
  // the local maxima 3 and 4): one peak, 4 (threshold 1.125 + 1.536 = 2.661).
  const auto b = an::load_statistics({0.0, 3.0, 2.0, 4.0, 0.0, 0.0, 0.0, 0.0});
  CHECK(b.peak_count == 1);
  CHECK(b.peak_mean == 4.0);

  // {0, 10, 0, 4, 0, 10, 0, 4, 0}: mean 28/9 = 3.111, std sqrt(232/9 - (28/9)^2) = 4.012.
  // k = 1 (threshold 7.12): the 4's cross the mean but stay below the threshold -> 2 peaks of 10.
  // k = 0 (threshold = mean): all four excursions count, mean peak (10 + 4 + 10 + 4) / 4 = 7.
  const std::vector<double> c{0.0, 10.0, 0.0, 4.0, 0.0, 10.0, 0.0, 4.0, 0.0};
  const auto c1 = an::load_statistics(c);
  CHECK(c1.std_dev == doctest::Approx(std::sqrt(232.0 / 9.0 - 28.0 * 28.0 / 81.0)).epsilon(1e-14).scale(0));
  CHECK(c1.peak_count == 2);
  CHECK(c1.peak_mean == 10.0);
  const auto c0 = an::load_statistics(c, 0.0);
  CHECK(c0.peak_count == 4);
  CHECK(c0.peak_mean == doctest::Approx(7.0).epsilon(1e-15).scale(0));
  CHECK(an::load_statistics(c, 2.0).peak_count == 0);  // threshold 11.1 > max

  // Maxima on the first or last sample are not confirmed local maxima and are not counted.
  const auto d = an::load_statistics({5.0, 0.0, 0.0, 1.0, 0.0, 0.0, 5.0}, 0.0);
  CHECK(d.peak_count == 0);
}

TEST_CASE("load_statistics: ten periods of a sine") {
  // sin(2 pi i / 20), i = 0..199: mean 0, std 1/sqrt(2) (exact for whole periods), one peak of 1 per
  // period at i = 5 (mod 20), all above the threshold 0.707.
  std::vector<double> x(200);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = std::sin(2.0 * icedem::math::pi<double> * static_cast<double>(i) / 20.0);
  }
  const auto s = an::load_statistics(x);
  CHECK(s.mean == doctest::Approx(0.0).epsilon(1e-14).scale(1.0));
  CHECK(s.std_dev == doctest::Approx(1.0 / std::sqrt(2.0)).epsilon(1e-14).scale(0));
  CHECK(s.peak_count == 10);
  CHECK(s.peak_mean == doctest::Approx(1.0).epsilon(1e-15).scale(0));
  CHECK(s.min == doctest::Approx(-1.0).epsilon(1e-15).scale(0));
}

TEST_CASE("load_statistics: constant record has no peaks") {
  const auto s = an::load_statistics(std::vector<double>(10, 0.1));
  CHECK(s.mean == doctest::Approx(0.1).epsilon(1e-15).scale(0));
  CHECK(s.std_dev < 1e-16);
  CHECK(s.peak_count == 0);
}

TEST_CASE("load_statistics rejects bad input, naming the parameter") {
  CHECK_THROWS_WITH_AS(an::load_statistics({}), doctest::Contains("x must be non-empty"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::load_statistics({1.0, 2.0}, -1.0), doctest::Contains("k must be"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::load_statistics({1.0, 2.0}, std::nan("")), doctest::Contains("k must be"),
                       std::invalid_argument);
}

TEST_CASE("linear_fit: exact line") {
  // y = 2.5 x - 1 on x = 0..9: residuals vanish, r2 = 1.
  std::vector<double> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(i);
    y.push_back(2.5 * i - 1.0);
  }
  const auto f = an::linear_fit(x, y);
  CHECK(f.slope == doctest::Approx(2.5).epsilon(1e-14).scale(0));
  CHECK(f.intercept == doctest::Approx(-1.0).epsilon(1e-14).scale(0));
  CHECK(f.r2 == doctest::Approx(1.0).epsilon(1e-14).scale(0));
}

TEST_CASE("linear_fit: hand-computed scattered points") {
  // x = {0,1,2,3}, y = {0,1,1,2}: Sxx = 5, Sxy = 3, Syy = 2 -> slope 0.6, intercept 1 - 0.6 * 1.5 = 0.1,
  // r2 = Sxy^2 / (Sxx Syy) = 0.9.
  const auto f = an::linear_fit({0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, 1.0, 2.0});
  CHECK(f.slope == doctest::Approx(0.6).epsilon(1e-14).scale(0));
  CHECK(f.intercept == doctest::Approx(0.1).epsilon(1e-14).scale(0));
  CHECK(f.r2 == doctest::Approx(0.9).epsilon(1e-14).scale(0));
  // Constant y: the horizontal line fits exactly, r2 is defined as 1.
  const auto g = an::linear_fit({0.0, 1.0, 2.0}, {4.0, 4.0, 4.0});
  CHECK(g.slope == 0.0);
  CHECK(g.intercept == 4.0);
  CHECK(g.r2 == 1.0);
}

TEST_CASE("linear_fit rejects bad input, naming the parameter") {
  CHECK_THROWS_WITH_AS(an::linear_fit({1.0, 2.0}, {1.0}), doctest::Contains("x and y must have the same size"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::linear_fit({1.0}, {1.0}), doctest::Contains("x must hold >= 2 points"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::linear_fit({2.0, 2.0, 2.0}, {1.0, 2.0, 3.0}), doctest::Contains("x must contain"),
                       std::invalid_argument);
}

TEST_CASE("power_law_fit: an exact power law gives its coefficient and exponent") {
  // Reference: y = 3.7 x^2 on the speeds of a study (0.2 ... 1 m/s) is a straight line of slope
  // 2 and intercept ln 3.7 in log-log, so the fit returns them to round-off; and y = 0.5 x^-1.5
  // (a falling law, x over three decades) likewise.
  std::vector<double> x{0.2, 0.3, 0.45, 0.6, 1.0}, y;
  for (double v : x) y.push_back(3.7 * v * v);
  const auto f = an::power_law_fit(x, y);
  CHECK(f.exponent == doctest::Approx(2.0).epsilon(1e-13).scale(0));
  CHECK(f.coefficient == doctest::Approx(3.7).epsilon(1e-13).scale(0));
  CHECK(f.r2 == doctest::Approx(1.0).epsilon(1e-13).scale(0));
  CHECK(f.exponent_error < 1e-13);
  std::vector<double> u{0.01, 0.1, 1.0, 10.0}, w;
  for (double v : u) w.push_back(0.5 * std::pow(v, -1.5));
  const auto g = an::power_law_fit(u, w);
  CHECK(g.exponent == doctest::Approx(-1.5).epsilon(1e-13).scale(0));
  CHECK(g.coefficient == doctest::Approx(0.5).epsilon(1e-13).scale(0));
}

TEST_CASE("power_law_fit: scattered points are fitted in log-log, by hand") {
  // x = {1, e, e^2}, y = {1, e^2, e^2}: in logs (0, 0), (1, 2), (2, 2), whose least-squares line
  // has slope Sxy / Sxx = 2 / 2 = 1 and intercept 4/3 - 1 = 1/3, r2 = Sxy^2 / (Sxx Syy) =
  // 4 / (2 x 8/3) = 0.75.
  const double e = std::exp(1.0);
  const auto f = an::power_law_fit({1.0, e, e * e}, {1.0, e * e, e * e});
  CHECK(f.exponent == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(f.coefficient == doctest::Approx(std::exp(1.0 / 3.0)).epsilon(1e-14));
  CHECK(f.r2 == doctest::Approx(0.75).epsilon(1e-14));
  // Residuals -1/3, 2/3, -1/3 about y = x + 1/3: SS_res = 2/3 on 1 degree of freedom, Sxx = 2, so
  // the exponent's standard error is sqrt(2/3 / 2) = sqrt(1/3); with two points there is none.
  CHECK(f.exponent_error == doctest::Approx(std::sqrt(1.0 / 3.0)).epsilon(1e-14));
  CHECK(std::isnan(an::power_law_fit({1.0, 2.0}, {1.0, 4.0}).exponent_error));
}

TEST_CASE("power_law_fit refuses what has no logarithm, naming the point") {
  CHECK_THROWS_WITH_AS(an::power_law_fit({1.0, 0.0}, {1.0, 2.0}), doctest::Contains("x[1] = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::power_law_fit({1.0, 2.0}, {-1.0, 2.0}), doctest::Contains("y[0] = -1"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::power_law_fit({1.0}, {1.0}), doctest::Contains("x must hold >= 2 points"),
                       std::invalid_argument);
}

TEST_CASE("quantile: Hyndman-Fan definition 7 on values known by hand") {
  using icedem::analysis::quantile;
  // Reference: NumPy's default, np.quantile([7, 1, 3, 10], q) = 1, 2.5, 5, 7.75, 10 for
  // q = 0, 0.25, 0.5, 0.75, 1 (sorted 1 3 7 10; h = 3 q).
  const std::vector<double> x{7, 1, 3, 10};
  CHECK(quantile(x, 0.0) == 1.0);
  CHECK(quantile(x, 0.25) == doctest::Approx(2.5).epsilon(1e-15));
  CHECK(quantile(x, 0.5) == doctest::Approx(5.0).epsilon(1e-15));
  CHECK(quantile(x, 0.75) == doctest::Approx(7.75).epsilon(1e-15));
  CHECK(quantile(x, 1.0) == 10.0);
  CHECK(quantile({4.0}, 0.3) == 4.0);
  CHECK_THROWS_AS(quantile({}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(quantile(x, 1.5), std::invalid_argument);
}

TEST_CASE("offset_power_fit: R = a + b v^2 and R = a + c v of the ship study's speed laws") {
  using icedem::analysis::offset_power_fit;
  // The study's design, 4 speeds x 2 seeds, on R = 1.5 + 10 v^2 N exactly: a and b come back to
  // rounding (1e-12), R^2 = 1; the straight line a + c v fits the same points worse.
  const std::vector<double> v{0.3, 0.3, 0.4, 0.4, 0.5, 0.5, 0.7, 0.7};
  std::vector<double> r;
  for (double s : v) r.push_back(1.5 + 10 * s * s);
  const auto q = offset_power_fit(v, r, 2);
  CHECK(std::abs(q.offset / 1.5 - 1) < 1e-12);
  CHECK(std::abs(q.coefficient / 10 - 1) < 1e-12);
  CHECK(q.exponent == 2);
  CHECK(std::abs(q.r2 - 1) < 1e-12);
  const auto l = offset_power_fit(v, r, 1);
  CHECK(l.r2 < q.r2);
  CHECK(l.r2 > 0.95);  // nearly straight over 0.3-0.7 m/s
  // A line's data give the line: R = 2 + 3 v.
  std::vector<double> line;
  for (double s : v) line.push_back(2 + 3 * s);
  const auto c = offset_power_fit(v, line, 1);
  CHECK(std::abs(c.offset / 2 - 1) < 1e-12);
  CHECK(std::abs(c.coefficient / 3 - 1) < 1e-12);
  CHECK(std::abs(c.r2 - 1) < 1e-12);
  // By hand: (0, 1), (1, 2), (2, 5) lie on 1 + v^2; the line of least squares through them is
  // 2/3 + 2 v, residuals 1/3, -2/3, 1/3: SS_res = 2/3 of SS_tot = 26/3, R^2 = 12/13.
  const auto h2 = offset_power_fit({0, 1, 2}, {1, 2, 5}, 2);
  CHECK(h2.offset == doctest::Approx(1).epsilon(1e-14));
  CHECK(h2.coefficient == doctest::Approx(1).epsilon(1e-14));
  const auto h1 = offset_power_fit({0, 1, 2}, {1, 2, 5}, 1);
  CHECK(h1.offset == doctest::Approx(2.0 / 3).epsilon(1e-14));
  CHECK(h1.coefficient == doctest::Approx(2).epsilon(1e-14));
  CHECK(h1.r2 == doctest::Approx(12.0 / 13).epsilon(1e-14));
  // Refused, naming what is wrong.
  CHECK_THROWS_WITH_AS(offset_power_fit({-1, 1}, {1, 2}, 2), doctest::Contains("x[0]"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(offset_power_fit({1, 2}, {1, 2}, 0), doctest::Contains("exponent"), std::invalid_argument);
  CHECK_THROWS_AS(offset_power_fit({1, 1}, {1, 2}, 2), std::invalid_argument);
}
