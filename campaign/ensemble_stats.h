// Statistics of replicate ensembles: what the regression needs to tell a changed
// distribution from another sample of the same one (Welch's t on the means, the
// Brown-Forsythe test on the spreads, Holm's correction over a whole suite) and how small
// a change it could have seen (the minimum detectable change at a given power). The
// distributions are Boost.Math's.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace rockcut {

struct SampleSummary {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); 0 when n < 2
};

SampleSummary summarize(const std::vector<double>& x);

struct TestResult {
  double statistic = 0.0;
  double df = 0.0;  // degrees of freedom (the denominator's for an F test)
  double p = 1.0;   // two-sided
};

// Welch's unequal-variance t-test of equal means (summaries of two samples, n >= 2 each).
// Two samples without spread: p = 1 when the means are equal, 0 otherwise.
TestResult welch_t_test(const SampleSummary& a, const SampleSummary& b);

// Paired t-test of a zero mean difference (replicate k of one run against replicate k of
// the other: the same seed, so the same packing and bond quantiles on the portable build;
// the specimen-to-specimen scatter cancels). n >= 2 differences. No spread: p = 1 when
// every difference is 0, 0 otherwise.
TestResult paired_t_test(const std::vector<double>& differences);

// Brown-Forsythe test of equal spreads: a one-way ANOVA of the absolute deviations from
// each sample's median (Levene's test made robust to the skewed distributions of a cut's
// energies). Two samples: F with (1, na + nb - 2) degrees of freedom.
TestResult brown_forsythe_test(const std::vector<double>& a, const std::vector<double>& b);

// Holm's step-down adjusted p-values (the family-wise error rate stays below alpha when
// every adjusted p >= alpha passes), in the order given.
std::vector<double> holm_adjust(const std::vector<double>& p);

// The smallest difference of means a two-sided Welch test at level alpha detects with
// the given power, for two samples of sizes na and nb that share the spread sd (normal
// approximation of the t's non-centrality, t quantiles at the Welch degrees of freedom).
double minimum_detectable_change(double sd, std::size_t na, std::size_t nb, double alpha,
                                 double power);

// The same for a paired test: the smallest mean difference of n pairs whose differences
// spread by sd_diff.
double minimum_detectable_shift(double sd_diff, std::size_t n, double alpha, double power);

// Two-sided Student t interval half-width of a mean: t_{1-(1-level)/2, n-1} sd / sqrt(n).
double t_interval_half_width(const SampleSummary& s, double level = 0.95);

// The replicates a mean needs for its two-sided Student t interval at `level` to be no
// wider than +-half_width when its values spread by sd: the smallest n >= 2 with
// t_{1-(1-level)/2, n-1} sd / sqrt(n) <= half_width. sd is a pilot's sample estimate taken
// as the truth; from 3 replicates it is known only to within a factor of about two, so the
// answer is a plan to revise once the next replicates are in, not a guarantee.
std::size_t replicates_for_half_width(double sd, double half_width, double level = 0.95);

// What a sample says of its own precision and of the replicates a target needs: the
// interval's half-width as a percentage of |mean|, and the replicates for +-target_pct of
// |mean| at the same spread. NaN / 0 where they are not defined (n < 2, a zero mean).
struct PrecisionPlan {
  double half_width_pct = NAN;
  std::size_t replicates_needed = 0;
};
PrecisionPlan precision_plan(const SampleSummary& s, double target_pct, double level = 0.95);

}  // namespace rockcut
