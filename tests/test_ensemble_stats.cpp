// The regression's statistics against numbers derived by hand: Student's t in closed
// form for 1, 2 and 4 degrees of freedom, Holm's step-down, and the detectable change
// checked by simulation (it must be detected with the power it was sized for).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "campaign/ensemble_stats.h"

namespace rockcut {
namespace {

TEST(EnsembleStats, SummaryIsTheSampleMeanAndDeviation) {
  const SampleSummary s = summarize({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(5.0 / 3.0));
  EXPECT_EQ(summarize({7.0}).sd, 0.0);
}

TEST(EnsembleStats, WelchTestMatchesStudentTInClosedForm) {
  // {0, 2} against {3, 5}: equal variances 2, t = -3 / sqrt(2), 2 degrees of freedom,
  // where the two-sided p is 1 - |t| / sqrt(2 + t^2).
  TestResult r = welch_t_test(summarize({0.0, 2.0}), summarize({3.0, 5.0}));
  EXPECT_NEAR(r.statistic, -3.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.df, 2.0, 1e-12);
  EXPECT_NEAR(r.p, 1.0 - 3.0 / std::sqrt(2.0) / std::sqrt(2.0 + 4.5), 1e-10);
  // {0, 2} against {3, 3}: all the variance on one side, 1 degree of freedom (Cauchy):
  // t = -2, p = 1 - 2 atan(2) / pi.
  r = welch_t_test(summarize({0.0, 2.0}), summarize({3.0, 3.0}));
  EXPECT_NEAR(r.statistic, -2.0, 1e-12);
  EXPECT_NEAR(r.df, 1.0, 1e-12);
  EXPECT_NEAR(r.p, 1.0 - 2.0 * std::atan(2.0) / M_PI, 1e-10);
  // Unequal sizes and spreads: the Welch-Satterthwaite degrees of freedom by hand.
  r = welch_t_test(summarize({1, 2, 3, 4, 5}), summarize({2, 4, 6, 8, 10}));
  EXPECT_NEAR(r.statistic, -3.0 / std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(r.df, 6.25 / (0.25 / 4.0 + 4.0 / 4.0), 1e-12);
  // No spread at all: equal means pass, different ones fail.
  EXPECT_EQ(welch_t_test(summarize({1, 1}), summarize({1, 1})).p, 1.0);
  EXPECT_EQ(welch_t_test(summarize({1, 1}), summarize({2, 2})).p, 0.0);
}

TEST(EnsembleStats, PairedTestIsAOneSampleTOnTheDifferences) {
  // {1, 2, 3}: mean 2, sd 1, t = 2 sqrt(3) on 2 degrees of freedom.
  const TestResult r = paired_t_test({1.0, 2.0, 3.0});
  EXPECT_NEAR(r.statistic, 2.0 * std::sqrt(3.0), 1e-12);
  EXPECT_EQ(r.df, 2.0);
  EXPECT_NEAR(r.p, 1.0 - 2.0 * std::sqrt(3.0) / std::sqrt(14.0), 1e-10);
  EXPECT_EQ(paired_t_test({0.0, 0.0, 0.0}).p, 1.0);  // the same numbers: nothing moved
  EXPECT_EQ(paired_t_test({0.5, 0.5}).p, 0.0);       // all moved alike
  // Its detectable shift: (t_{1-a/2} + t_power) sd / sqrt(n) on n - 1 df; for n = 2,
  // alpha = 0.1, power 0.95, both quantiles are t_{0.95, 1} = tan(0.45 pi).
  EXPECT_NEAR(minimum_detectable_shift(1.0, 2, 0.1, 0.95),
              2.0 * std::tan(0.45 * M_PI) / std::sqrt(2.0), 1e-9);
}

// The replicates for a target half-width, from tabulated t quantiles: sd 10, +-10:
// n = 6 gives t(0.975, 5) 10 / sqrt 6 = 2.5706 x 4.0825 = 10.49, too wide; n = 7 gives
// 2.4469 x 3.7796 = 9.25. sd 1, +-0.5: n = 17 gives 2.1199 / 4.1231 = 0.514, n = 18
// gives 2.1098 / 4.2426 = 0.497.
TEST(EnsembleStats, ReplicatesForAHalfWidthAreTheFirstCountWhoseTIntervalFits) {
  EXPECT_EQ(replicates_for_half_width(10.0, 10.0), 7u);
  EXPECT_EQ(replicates_for_half_width(1.0, 0.5), 18u);
  EXPECT_EQ(replicates_for_half_width(0.0, 1.0), 2u);  // no spread: the fewest with an interval
  EXPECT_EQ(replicates_for_half_width(1.0, 100.0), 2u);
  // The count it gives is the first one that fits: one fewer does not.
  for (const double sd : {0.3, 2.0, 17.0}) {
    const std::size_t n = replicates_for_half_width(sd, 1.0);
    EXPECT_LE(t_interval_half_width({n, 0.0, sd}), 1.0);
    if (n > 2) {
      EXPECT_GT(t_interval_half_width({n - 1, 0.0, sd}), 1.0);
    }
  }
  EXPECT_THROW(replicates_for_half_width(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(replicates_for_half_width(-1.0, 1.0), std::invalid_argument);
  // As a percentage of the mean: {90, 100, 110} (sd 10) is +-24.8 % at n = 3 and needs 7
  // for +-10 %; one value, or a zero mean, says nothing.
  const PrecisionPlan p = precision_plan(summarize({90.0, 100.0, 110.0}), 10.0);
  EXPECT_NEAR(p.half_width_pct, 4.302652729749464 * 10.0 / std::sqrt(3.0), 1e-9);
  EXPECT_EQ(p.replicates_needed, 7u);
  EXPECT_EQ(precision_plan(summarize({5.0}), 10.0).replicates_needed, 0u);
  EXPECT_TRUE(std::isnan(precision_plan(summarize({-1.0, 1.0}), 10.0).half_width_pct));
}

TEST(EnsembleStats, BrownForsytheIsAnAnovaOfDeviationsFromTheMedians) {
  // {1,2,3}: deviations {1,0,1}; {2,4,9}: {2,0,5}. Between 25/6, within 40/3 on 4 df:
  // F = 1.25 on (1, 4), whose p is the two-sided t's with t^2 = F on 4 df,
  // 1 - a (1 + (1 - a^2) / 2) with a = t / sqrt(4 + t^2).
  const TestResult r = brown_forsythe_test({1, 2, 3}, {2, 4, 9});
  EXPECT_NEAR(r.statistic, 1.25, 1e-12);
  EXPECT_NEAR(r.df, 4.0, 0.0);
  const double a = std::sqrt(1.25 / 5.25);
  EXPECT_NEAR(r.p, 1.0 - a * (1.0 + (1.0 - a * a) / 2.0), 1e-10);
  // A shift alone does not change the spread.
  EXPECT_NEAR(brown_forsythe_test({1, 2, 3, 7}, {11, 12, 13, 17}).p, 1.0, 1e-12);
}

TEST(EnsembleStats, HolmStepsDown) {
  // Sorted 0.005 (x4), 0.01 (x3), 0.03 (x2), 0.04 (x1, raised to the running maximum).
  const std::vector<double> adj = holm_adjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
  EXPECT_EQ(holm_adjust({0.9, 0.8})[0], 1.0);  // capped at 1
}

TEST(EnsembleStats, DetectableChangeIsDetectedWithItsPower) {
  // Large samples: (z_0.975 + z_0.9) sd sqrt(2 / n).
  EXPECT_NEAR(minimum_detectable_change(1.0, 5000, 5000, 0.05, 0.9),
              (1.959964 + 1.281552) * std::sqrt(2.0 / 5000.0), 2e-5);
  // Small samples, by simulation: two normal ensembles of 8 whose means differ by the
  // detectable change are told apart at alpha in ~90 % of the draws.
  const std::size_t n = 8;
  const double alpha = 0.01, delta = minimum_detectable_change(1.0, n, n, alpha, 0.9);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  int detected = 0;
  const int trials = 4000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> a(n), b(n);
    for (auto& v : a) v = g(rng);
    for (auto& v : b) v = g(rng) + delta;
    detected += welch_t_test(summarize(a), summarize(b)).p < alpha;
  }
  EXPECT_NEAR(detected / static_cast<double>(trials), 0.9, 0.03);
  // And at no change, false alarms at about alpha.
  int alarms = 0;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> a(n), b(n);
    for (auto& v : a) v = g(rng);
    for (auto& v : b) v = g(rng);
    alarms += welch_t_test(summarize(a), summarize(b)).p < 0.05;
  }
  EXPECT_NEAR(alarms / static_cast<double>(trials), 0.05, 0.015);
}

TEST(EnsembleStats, StudentIntervalOfTwoValues) {
  // n = 2: t_{0.975, 1} = tan(0.475 pi) = 12.7062, times sd / sqrt(2).
  const SampleSummary s = summarize({0.0, 2.0});
  EXPECT_NEAR(t_interval_half_width(s), std::tan(0.475 * M_PI) * std::sqrt(2.0) / std::sqrt(2.0),
              1e-9);
}

}  // namespace
}  // namespace rockcut
