#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/cutting/cut_signal.h"

namespace rockcut {
namespace {

constexpr double kMm = 1e-3;  // positions are in metres

// Positions 0 .. length at a fixed sampling distance.
std::vector<double> positions(double length, double dx) {
  const auto n = static_cast<std::size_t>(std::llround(length / dx)) + 1;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i) * dx;
  return x;
}

// Zero-mean chipping sawtooth: slow build-up, sudden drop; amplitude a, std a/sqrt(3).
double sawtooth(double x, double period, double a) {
  const double phase = x / period - std::floor(x / period);
  return a * (2.0 * phase - 1.0);
}

struct Chipping {
  double plateau = 1000.0;  // N
  double peak = 1600.0;     // N, at full engagement
  double engage = 3 * kMm;  // ramp 0 -> peak
  double settle = 5 * kMm;  // peak decays linearly to the plateau: designed transient end
  double saw_amplitude = 250.0;
  double saw_period = 0.8 * kMm;
  double noise = 50.0;
  double design_std() const {
    return std::sqrt(saw_amplitude * saw_amplitude / 3.0 + noise * noise);
  }
};

// Ramp over the engagement, initial peak, then a chipping plateau with noise.
std::vector<double> chipping_signal(const std::vector<double>& x, const Chipping& c,
                                    std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, c.noise);
  std::vector<double> f(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    double v;
    if (xi < c.engage) {
      v = c.peak * xi / c.engage;
    } else if (xi < c.settle) {
      v = c.peak + (c.plateau - c.peak) * (xi - c.engage) / (c.settle - c.engage);
    } else {
      v = c.plateau + sawtooth(xi - c.settle, c.saw_period, c.saw_amplitude);
    }
    f[i] = v + noise(rng);
  }
  return f;
}

TEST(CutSignalMovingAverage, ConstantStaysConstant) {
  const std::vector<double> v(57, 0.1);
  for (std::size_t n : {1u, 3u, 11u, 41u, 201u}) {
    const std::vector<double> m = moving_average(v, n);
    ASSERT_EQ(m.size(), v.size());
    for (double value : m) EXPECT_NEAR(value, 0.1, 1e-15) << "n = " << n;
  }
}

TEST(CutSignalMovingAverage, LineStaysLineIncludingEnds) {
  std::vector<double> v(100);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 3.0 - 0.7 * static_cast<double>(i);
  for (std::size_t n : {3u, 9u, 51u, 999u}) {
    const std::vector<double> m = moving_average(v, n);
    for (std::size_t i = 0; i < v.size(); ++i) {
      EXPECT_NEAR(m[i], v[i], 1e-12) << "n = " << n << ", i = " << i;
    }
  }
}

TEST(CutSignalMovingAverage, KnownValuesAndBadWindow) {
  const std::vector<double> v = {1, 2, 3, 10, 4};
  // Windows: {1}, {1,2,3}, {2,3,10}, {3,10,4}, {4}; with n = 5 the middle one is all five.
  const std::vector<double> m3 = moving_average(v, 3);
  const std::vector<double> want3 = {1, 2, 5, 17.0 / 3, 4};
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_DOUBLE_EQ(m3[i], want3[i]);
  const std::vector<double> m5 = moving_average(v, 5);
  EXPECT_DOUBLE_EQ(m5[1], 2.0);
  EXPECT_DOUBLE_EQ(m5[2], 4.0);
  EXPECT_EQ(moving_average(v, 1), v);
  EXPECT_TRUE(moving_average({}, 5).empty());
  EXPECT_THROW(moving_average(v, 4), std::invalid_argument);
  EXPECT_THROW(moving_average(v, 0), std::invalid_argument);
}

TEST(CutSignalStats, KnownVectors) {
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  const SignalStats s = stats(v, 0, v.size());
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), 1e-14);  // sample standard deviation
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_DOUBLE_EQ(s.min, 2.0);

  const SignalStats sub = stats(v, 4, 7);  // {5, 5, 7}
  EXPECT_EQ(sub.n, 3u);
  EXPECT_DOUBLE_EQ(sub.mean, 17.0 / 3);
  EXPECT_NEAR(sub.std, std::sqrt((2 * 4.0 / 9 + 16.0 / 9) / 2), 1e-14);
  EXPECT_DOUBLE_EQ(sub.max, 7.0);
  EXPECT_DOUBLE_EQ(sub.min, 5.0);

  const SignalStats one = stats(v, 7, 8);
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 9.0);
  EXPECT_DOUBLE_EQ(one.std, 0.0);
  EXPECT_EQ(stats(v, 3, 3).n, 0u);
  EXPECT_THROW(stats(v, 5, 4), std::invalid_argument);
  EXPECT_THROW(stats(v, 0, 9), std::invalid_argument);
}

TEST(CutSignalSteady, ChippingWindowStartsAfterRampAndPeak) {
  const Chipping c;
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    const std::vector<double> ft = chipping_signal(x, c, seed);
    const SteadyWindow w = steady_state_window(x, ft, c.engage);
    ASSERT_TRUE(w.found) << w.note;
    EXPECT_EQ(w.method, "mser+band");
    EXPECT_NEAR(w.x_begin, c.settle, 1 * kMm) << w.note;
    EXPECT_DOUBLE_EQ(w.x_begin, x[w.begin]);
    EXPECT_DOUBLE_EQ(w.x_end, x[w.end - 1]);
    // The end keeps the record less a small margin.
    EXPECT_GT(w.x_end, 19.5 * kMm);
    EXPECT_LE(w.end, x.size());
    const SignalStats s = stats(ft, w.begin, w.end);
    EXPECT_NEAR(s.mean, c.plateau, 0.02 * c.plateau) << w.note;
    EXPECT_NEAR(s.std, c.design_std(), 0.02 * c.design_std()) << w.note;
  }
}

TEST(CutSignalSteady, OneLargeChipLaterDoesNotMoveTheStart) {
  // A chip building up to +60 % of the plateau at 10-11 mm belongs to the steady state;
  // the global MSER minimum would start the window after it.
  const Chipping c;
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  std::vector<double> ft = chipping_signal(x, c, 11);
  for (std::size_t i = 1000; i < 1100; ++i) {
    ft[i] += 600.0 * static_cast<double>(i - 1000) / 100.0;
  }
  const SteadyWindow w = steady_state_window(x, ft, c.engage);
  ASSERT_TRUE(w.found) << w.note;
  EXPECT_NEAR(w.x_begin, c.settle, 1 * kMm) << w.note;
}

TEST(CutSignalSteady, ConfinedRibbonBuildUpIsExcluded) {
  // Under confinement: no peak, the force climbs on after engagement while the crushed
  // ribbon forms (3 -> 7 mm), then a quiet crushing plateau.
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  const double plateau = 2500.0, ribbon_end = 7 * kMm;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.03 * plateau);
  std::vector<double> ft(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    double v = plateau;
    if (xi < 3 * kMm) {
      v = 0.6 * plateau * xi / (3 * kMm);
    } else if (xi < ribbon_end) {
      v = plateau * (0.6 + 0.4 * (xi - 3 * kMm) / (ribbon_end - 3 * kMm));
    }
    ft[i] = v + noise(rng);
  }
  const SteadyWindow w = steady_state_window(x, ft, 3 * kMm);
  ASSERT_TRUE(w.found) << w.note;
  EXPECT_NEAR(w.x_begin, ribbon_end, 1 * kMm) << w.note;
  EXPECT_NEAR(stats(ft, w.begin, w.end).mean, plateau, 0.02 * plateau) << w.note;
}

TEST(CutSignalSteady, SlowDriftStillYieldsAWindow) {
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  const double level = 800.0;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05 * level);
  std::vector<double> ft(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    // +15 % over the record, and a mild sawtooth.
    const double drifting =
        level * (1.0 + 0.15 * (xi - 10 * kMm) / (20 * kMm)) + sawtooth(xi, 1.1 * kMm, 0.1 * level);
    ft[i] = (xi < 3 * kMm ? drifting * xi / (3 * kMm) : drifting) + noise(rng);
  }
  const SteadyWindow w = steady_state_window(x, ft, 3 * kMm);
  ASSERT_TRUE(w.found) << w.note;
  EXPECT_EQ(w.method, "mser+band");
  // The drift does not push the start late: the window keeps most of the plateau.
  EXPECT_GE(w.x_begin, 3 * kMm);
  EXPECT_LT(w.x_begin, 5 * kMm) << w.note;
}

TEST(CutSignalSteady, NeverSettlingFallsBackToLastHalf) {
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 20.0);
  std::vector<double> growing(x.size()), swinging(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = x[i] / (20 * kMm);
    growing[i] = 1000.0 * u * u + noise(rng);  // keeps rising to the end
    swinging[i] = 1000.0 * (1.0 + 0.6 * std::sin(2 * std::numbers::pi * x[i] / (8 * kMm))) +
                  noise(rng);  // level swings slower than any block averages out
  }
  for (const auto* ft : {&growing, &swinging}) {
    const SteadyWindow w = steady_state_window(x, *ft, 3 * kMm);
    EXPECT_FALSE(w.found) << w.note;
    EXPECT_EQ(w.method, "fallback-last-50%");
    EXPECT_FALSE(w.note.empty());
    EXPECT_NEAR(w.x_begin, 10 * kMm, 0.011 * kMm);
    EXPECT_EQ(w.end, x.size() - 40);  // same end margin as a found window (2 %)
  }
}

TEST(CutSignalSteady, DefaultEngagementAndBadInput) {
  // Engagement <= 0 takes 10 % of the record as the floor of the start.
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  const std::vector<double> flat(x.size(), 500.0);
  const SteadyWindow w = steady_state_window(x, flat, 0.0);
  ASSERT_TRUE(w.found) << w.note;
  EXPECT_NEAR(w.x_begin, 2 * kMm, 1e-12);
  EXPECT_NEAR(stats(flat, w.begin, w.end).mean, 500.0, 1e-9);

  EXPECT_THROW(steady_state_window(x, std::vector<double>(3, 1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(steady_state_window({0.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(steady_state_window({0.0}, {1.0}, 0.0), std::invalid_argument);
}

TEST(CutSignalMetrics, SpecificEnergyDrillingStrengthAggressiveness) {
  const std::vector<double> x = positions(10 * kMm, 0.1 * kMm);
  const std::size_t n = x.size();
  std::vector<double> ft(n), fn(n), fl(n), cracks(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double wave = (i % 2 == 0) ? 1.0 : -1.0;
    ft[i] = 855.0 + 100.0 * wave;
    fn[i] = 1710.0 - 50.0 * wave;
    fl[i] = -20.0 + 5.0 * wave;
  }
  SteadyWindow w;
  w.begin = 20;
  w.end = 80;                 // 60 samples, 30 of each sign
  const double ac = 1.71e-6;  // m^2: 13 mm cutter, 15 deg, DOC 0.5 mm
  const CutMetrics m = cut_metrics(x, ft, fn, fl, cracks, w, ac);
  EXPECT_NEAR(m.ft_mean, 855.0, 1e-9);
  EXPECT_NEAR(m.fn_mean, 1710.0, 1e-9);
  EXPECT_NEAR(m.fl_mean, -20.0, 1e-9);
  EXPECT_NEAR(m.ft_std, 100.0 * std::sqrt(60.0 / 59.0), 1e-9);
  EXPECT_NEAR(m.fn_std, 50.0 * std::sqrt(60.0 / 59.0), 1e-9);
  EXPECT_NEAR(m.fl_std, 5.0 * std::sqrt(60.0 / 59.0), 1e-9);
  EXPECT_DOUBLE_EQ(m.ft_max, 955.0);
  EXPECT_DOUBLE_EQ(m.fn_max, 1760.0);
  EXPECT_DOUBLE_EQ(m.fl_max, -15.0);
  EXPECT_NEAR(m.e, 5e8, 1e-2);  // 500 MPa
  EXPECT_NEAR(m.s, 1e9, 1e-2);  // 1000 MPa
  EXPECT_NEAR(m.m, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.cracks_penetration, 0.0);
  EXPECT_DOUBLE_EQ(m.cracks_per_mm, 0.0);

  EXPECT_THROW(cut_metrics(x, ft, fn, fl, cracks, w, 0.0), std::invalid_argument);
  EXPECT_THROW(cut_metrics(x, ft, fn, std::vector<double>(3), cracks, w, ac),
               std::invalid_argument);
  SteadyWindow bad;
  bad.begin = 5;
  bad.end = n + 1;
  EXPECT_THROW(cut_metrics(x, ft, fn, fl, cracks, bad, ac), std::invalid_argument);
}

TEST(CutSignalMetrics, CrackRateFromLinearCumulativeCount) {
  // 100 cracks while the cutter penetrates (first 4 mm), then 40 per mm.
  const std::vector<double> x = positions(20 * kMm, 0.01 * kMm);
  std::vector<double> cracks(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double x_mm = x[i] / kMm;
    cracks[i] = x_mm < 4.0 ? 25.0 * x_mm : 100.0 + 40.0 * (x_mm - 4.0);
  }
  SteadyWindow w;
  w.begin = 400;  // x = 4 mm
  w.end = 1901;   // x = 19 mm
  EXPECT_NEAR(rate_per_mm(x, cracks, w), 40.0, 1e-9);
  // Positions in mm instead of metres.
  std::vector<double> x_mm(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x_mm[i] = x[i] / kMm;
  EXPECT_NEAR(rate_per_mm(x_mm, cracks, w, 1.0), 40.0, 1e-9);

  const std::vector<double> ones(x.size(), 1.0);
  const CutMetrics m = cut_metrics(x, ones, ones, ones, cracks, w, 1e-6);
  EXPECT_NEAR(m.cracks_penetration, 100.0, 1e-9);
  EXPECT_NEAR(m.cracks_per_mm, 40.0, 1e-9);

  SteadyWindow empty;
  empty.begin = empty.end = 10;
  EXPECT_THROW(rate_per_mm(x, cracks, empty), std::invalid_argument);
  EXPECT_THROW(rate_per_mm(x, std::vector<double>(5), w), std::invalid_argument);
}

// Batch means by hand: 10 batches of 10 samples alternating 90 / 110 N, with 5 samples
// before them (the remainder, dropped at the window's start) at an absurd value.
TEST(CutSignalPrecision, BatchMeansHalfWidthByHand) {
  std::vector<double> ft(105), fn(105);
  for (std::size_t i = 0; i < 5; ++i) ft[i] = 1e6;
  for (std::size_t k = 0; k < 10; ++k)
    for (std::size_t i = 0; i < 10; ++i) ft[5 + 10 * k + i] = k % 2 ? 110.0 : 90.0;
  for (std::size_t i = 0; i < ft.size(); ++i) fn[i] = ft[i] / 2.0;  // M = 2 exactly
  SteadyWindow w;
  w.begin = 0;
  w.end = 105;
  const WindowPrecision p = window_precision(ft, fn, w);
  EXPECT_EQ(p.batches, 10U);
  EXPECT_EQ(p.batch_size, 10U);
  // Batch means +-10 about 100: sd = 10 sqrt(10/9); t(0.975, 9) = 2.2621571628.
  const double half = 2.2621571628 * 10.0 * std::sqrt(10.0 / 9.0) / std::sqrt(10.0);
  EXPECT_NEAR(p.ft_half, half, 1e-8);
  EXPECT_NEAR(p.fn_half, half / 2.0, 1e-8);
  EXPECT_NEAR(p.e_pct, half, 1e-8);  // mean 100 N: the half-width in N is the %
  EXPECT_NEAR(p.m_pct, 0.0, 1e-9);   // Ft and Fn move together: M is exact
  // Fn constant instead: the ratio's batch residuals are Ft's, over mean Fn = 50.
  const std::vector<double> flat(105, 50.0);
  const WindowPrecision q = window_precision(ft, flat, w);
  EXPECT_NEAR(q.m_pct, half, 1e-8);  // (half / 50) / M 2, in %

  // A ramp 100 -> 199 N over 100 samples: the line rises by 99 N, mean 149.5 N.
  std::vector<double> ramp(100), ones(100, 1.0);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 100.0 + static_cast<double>(i);
  SteadyWindow all;
  all.end = ramp.size();
  EXPECT_NEAR(window_precision(ramp, ones, all).ft_drift_pct, 100.0 * 99.0 / 149.5, 1e-9);
  EXPECT_NEAR(window_precision(ones, ones, all).ft_drift_pct, 0.0, 1e-12);

  // Too short to batch: 19 samples make batches of one.
  w.end = 19;
  const WindowPrecision s = window_precision(ft, fn, w);
  EXPECT_EQ(s.batches, 0U);
  EXPECT_TRUE(std::isnan(s.e_pct));
  EXPECT_THROW(window_precision(ft, std::vector<double>(3), w), std::invalid_argument);
  EXPECT_THROW(window_precision(ft, fn, w, 1), std::invalid_argument);
  EXPECT_THROW(window_precision(ft, fn, w, 10, 1.0), std::invalid_argument);
}

// Correlated samples (AR(1), phi 0.8: an integrated correlation time of 9 samples): the naive
// standard error of the window mean is far too small, batch means are not. Over 400
// windows of 300 samples about a known mean, the batch-means 95 % interval covers it
// close to 95 % of the time; the i.i.d. interval with the same samples covers it far
// less often.
TEST(CutSignalPrecision, BatchMeansCoverCorrelatedSignals) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr double kMean = 100.0, kPhi = 0.8;
  int covered = 0, covered_iid = 0;
  constexpr int kWindows = 400;
  for (int r = 0; r < kWindows; ++r) {
    std::vector<double> ft(300), fn(300, 1.0);
    double e = noise(rng) / std::sqrt(1.0 - kPhi * kPhi);  // stationary from the start
    for (double& v : ft) {
      v = kMean + 5.0 * e;
      e = kPhi * e + noise(rng);
    }
    SteadyWindow w;
    w.begin = 0;
    w.end = ft.size();
    const WindowPrecision p = window_precision(ft, fn, w);
    const SignalStats st = stats(ft, 0, ft.size());
    if (std::abs(st.mean - kMean) <= p.ft_half) ++covered;
    if (std::abs(st.mean - kMean) <= 1.968 * st.std / std::sqrt(300.0)) ++covered_iid;
  }
  const double coverage = static_cast<double>(covered) / kWindows;
  EXPECT_GT(coverage, 0.88);
  EXPECT_LT(coverage, 0.99);
  EXPECT_LT(static_cast<double>(covered_iid) / kWindows, 0.6);
}

// The drift's half-width by hand: batch means 100 + 2k + (+-1) (k = 0..9, the sign
// alternating), batches of 10 samples. Their least-squares line has slope
// 2 + 1 x sum(u_k (-1)^k) / sum(u_k^2) per batch, u_k = k - 4.5: sum(u (-1)^k) = -5,
// sum(u^2) = 82.5. The residuals about it give se; the drift over the window's 99
// sample spacings is slope / 10 x 99.
TEST(CutSignalPrecision, DriftHalfWidthByHand) {
  std::vector<double> ft(100), fn(100, 1.0);
  for (std::size_t k = 0; k < 10; ++k)
    for (std::size_t i = 0; i < 10; ++i)
      ft[10 * k + i] = 100.0 + 2.0 * static_cast<double>(k) + (k % 2 ? -1.0 : 1.0);
  SteadyWindow w;
  w.end = ft.size();
  const WindowPrecision p = window_precision(ft, fn, w);
  const double slope = 2.0 - 5.0 / 82.5;
  double ssr = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double u = k - 4.5;
    const double r = (k % 2 ? -1.0 : 1.0) - (slope - 2.0) * u;
    ssr += r * r;
  }
  const double se = std::sqrt(ssr / 8.0 / 82.5);
  const double t8 = 2.3060041350;  // t(0.975, 8)
  EXPECT_NEAR(p.ft_drift_half_pct, 100.0 * t8 * se / 10.0 * 99.0 / 109.0, 1e-8);
  // The drift (18 % of the mean) is far above its half-width (~1.7 %) and above 10 %.
  EXPECT_GT(p.ft_drift_pct, 15.0);
  EXPECT_TRUE(p.drifting());
  EXPECT_FALSE(p.drifting(20.0));  // below a practical threshold of 20 %: not drifting
  // Too few batches for a line with scatter: NaN, and never called drifting.
  const WindowPrecision q = window_precision(ft, fn, w, 2);
  EXPECT_TRUE(std::isnan(q.ft_drift_half_pct));
  EXPECT_FALSE(q.drifting());
}

// A stationary correlated signal is called drifting rarely, a ramp of +30 % under the
// same noise nearly always: the E5 cuts' drift against their chipping (windows of 250
// samples, a CV of ~8 %). The nominal false-alarm rate is 5 %; batches of 25 samples are
// still slightly correlated at phi 0.8, which the bound allows for.
TEST(CutSignalPrecision, DriftTestSeparatesARampFromNoise) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr double kPhi = 0.8;
  int false_alarms = 0, detected = 0;
  constexpr int kWindows = 300;
  for (int r = 0; r < kWindows; ++r) {
    std::vector<double> flat(250), ramp(250), fn(250, 1.0);
    double e = noise(rng) / std::sqrt(1.0 - kPhi * kPhi);
    for (std::size_t i = 0; i < flat.size(); ++i) {
      flat[i] = 100.0 + 5.0 * e;
      ramp[i] = 85.0 + 30.0 * static_cast<double>(i) / 249.0 + 5.0 * e;
      e = kPhi * e + noise(rng);
    }
    SteadyWindow w;
    w.end = flat.size();
    if (window_precision(flat, fn, w).drifting()) ++false_alarms;
    if (window_precision(ramp, fn, w).drifting()) ++detected;
  }
  EXPECT_LT(static_cast<double>(false_alarms) / kWindows, 0.07);
  EXPECT_GT(static_cast<double>(detected) / kWindows, 0.95);
}

// Replays the early stop sample by sample over a whole record, as a cut checks it:
// the first sample at which precision_stop says stop (x.size() when none).
std::size_t first_stop(const std::vector<double>& x, const std::vector<double>& ft,
                       const std::vector<double>& fn, double engagement,
                       const PrecisionTarget& target, std::size_t every = 1) {
  for (std::size_t n = every; n <= x.size(); n += every) {
    if (n < 10) continue;
    const auto head = [n](const std::vector<double>& v) {
      return std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    };
    if (precision_stop(head(x), head(ft), head(fn), engagement, target).stop) return n;
  }
  return x.size();
}

TEST(CutSignalStop, NoTargetNeverStops) {
  const std::vector<double> x = positions(20 * kMm, 0.1 * kMm);
  const std::vector<double> ft = chipping_signal(x, Chipping{}, 1), fn(x.size(), 800.0);
  const StopCheck c = precision_stop(x, ft, fn, 3 * kMm, PrecisionTarget{});
  EXPECT_FALSE(c.stop);
  EXPECT_EQ(c.why, "no precision target");
}

// A chipping cut stops at the first sample where its steady window spans the minimum
// travel and pins E and M down to the target; there its window and precision are what a
// fresh steady_state_window and window_precision of that record give, and one sample
// earlier it would not have stopped. A tighter target stops later.
TEST(CutSignalStop, AChippingCutStopsWhenItsWindowIsLongAndPreciseEnough) {
  const std::vector<double> x = positions(30 * kMm, 0.1 * kMm);
  const std::vector<double> ft = chipping_signal(x, Chipping{}, 3);
  std::vector<double> fn(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) fn[i] = 0.8 * ft[i] + 20.0;
  const PrecisionTarget target{4.0, 5 * kMm};
  const std::size_t n = first_stop(x, ft, fn, 3 * kMm, target);
  ASSERT_LT(n, x.size()) << "a steady chipping cut never reached +-4 %";
  const auto head = [](const std::vector<double>& v, std::size_t m) {
    return std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m));
  };
  const StopCheck c = precision_stop(head(x, n), head(ft, n), head(fn, n), 3 * kMm, target);
  ASSERT_TRUE(c.stop);
  EXPECT_EQ(c.why, "precision reached");
  const SteadyWindow w = steady_state_window(head(x, n), head(ft, n), 3 * kMm);
  EXPECT_EQ(c.window.begin, w.begin);
  EXPECT_EQ(c.window.end, w.end);
  EXPECT_GE(c.window.x_end - c.window.x_begin, 5 * kMm);
  const WindowPrecision p = window_precision(head(ft, n), head(fn, n), w);
  EXPECT_EQ(c.precision.e_pct, p.e_pct);
  EXPECT_LE(p.e_pct, 4.0);
  EXPECT_LE(p.m_pct, 4.0);
  EXPECT_FALSE(
      precision_stop(head(x, n - 1), head(ft, n - 1), head(fn, n - 1), 3 * kMm, target).stop);
  // The stopped mean is the plateau's, within its own interval.
  EXPECT_NEAR(stats(ft, w.begin, w.end).mean, 1000.0, 1000.0 * p.e_pct / 100.0);
  const std::size_t later = first_stop(x, ft, fn, 3 * kMm, PrecisionTarget{1.5, 5 * kMm});
  EXPECT_GT(later, n);
}

// A force that keeps rising never stops, however small its batch scatter: a precise
// answer to the wrong question (docs/cutting-experiments.md, E5) is not a result.
TEST(CutSignalStop, ARisingForceNeverStops) {
  const std::vector<double> x = positions(20 * kMm, 0.1 * kMm);
  std::vector<double> ft(x.size()), fn(x.size(), 500.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 10.0);
  for (std::size_t i = 0; i < x.size(); ++i) ft[i] = 800.0 + 30.0 * x[i] / kMm + noise(rng);
  EXPECT_EQ(first_stop(x, ft, fn, 2 * kMm, PrecisionTarget{5.0, 5 * kMm}), x.size());
  const StopCheck c = precision_stop(x, ft, fn, 2 * kMm, PrecisionTarget{5.0, 5 * kMm});
  EXPECT_FALSE(c.stop);
  EXPECT_FALSE(c.why.empty());
}

// Stopping on the interval's own width biases the answer toward runs whose scatter
// happened to be low. Checked once a millimetre (10 samples), as a cut checks, over 120
// correlated records (AR(1), phi 0.5, after a transient), the stopped mean still lies
// within its stopped 95 % interval of the true mean in about 95 % of them (bound 0.85 for
// 120 records). At phi 0.8 it is 80 % (92 % over the whole record): docs/cutting.md.
TEST(CutSignalStop, TheStoppedIntervalStillCoversTheMean) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr double kMean = 1000.0, kPhi = 0.5;
  const std::vector<double> x = positions(25 * kMm, 0.1 * kMm);
  const PrecisionTarget target{3.0, 5 * kMm};
  const std::size_t every = stop_check_every(0.1 * kMm, target);
  ASSERT_EQ(every, 10u);
  int stopped = 0, covered = 0;
  constexpr int kRecords = 120;
  for (int r = 0; r < kRecords; ++r) {
    std::vector<double> ft(x.size()), fn(x.size(), 700.0);
    double e = noise(rng) / std::sqrt(1.0 - kPhi * kPhi);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ramp = x[i] < 2 * kMm ? x[i] / (2 * kMm) : 1.0;
      ft[i] = kMean * ramp + 60.0 * e;
      e = kPhi * e + noise(rng);
    }
    const std::size_t n = first_stop(x, ft, fn, 2 * kMm, target, every);
    if (n == x.size()) continue;
    ++stopped;
    const std::vector<double> hx(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    const std::vector<double> hf(ft.begin(), ft.begin() + static_cast<std::ptrdiff_t>(n));
    const std::vector<double> hn(fn.begin(), fn.begin() + static_cast<std::ptrdiff_t>(n));
    const StopCheck c = precision_stop(hx, hf, hn, 2 * kMm, target);
    const double mean = stats(hf, c.window.begin, c.window.end).mean;
    if (std::abs(mean - kMean) <= c.precision.ft_half) ++covered;
  }
  ASSERT_GT(stopped, kRecords / 2);
  EXPECT_GT(static_cast<double>(covered) / stopped, 0.85);
}

}  // namespace
}  // namespace rockcut
