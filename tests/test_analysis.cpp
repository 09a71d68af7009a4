// The analysis layer on synthetic data with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "campaign/analysis/analysis.h"

namespace rockcut {
namespace {

// Deterministic pseudo-noise, uniform in [-1, 1]: mt19937's raw output is fixed by the
// standard (the distributions are not), so every platform sees the same numbers.
double noise(std::size_t i) {
  static const std::vector<double> table = [] {
    std::mt19937 gen(20240605u);
    std::vector<double> v(64);
    for (double& x : v) x = 2.0 * static_cast<double>(gen()) / 4294967295.0 - 1.0;
    return v;
  }();
  return table.at(i);
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// ---- fit_line ----

TEST(AnalysisLine, HandComputedFitAndStandardErrors) {
  // x = 0..3, y = 1, 3, 2, 5: x mean 1.5, y mean 2.75, Sxx = 5, Sxy = 5.5 -> slope 1.1,
  // intercept 2.75 - 1.1 * 1.5 = 1.1. Residuals -0.1, 0.8, -1.3, 0.6: RSS = 2.7, s^2 = 1.35;
  // se(slope) = sqrt(1.35 / 5) = 0.519615, se(intercept) = sqrt(1.35 (1/4 + 2.25/5)) =
  // sqrt(0.945) = 0.972111; TSS = 8.75 -> R^2 = 1 - 2.7/8.75 = 0.691429.
  const LineFit f = fit_line({0, 1, 2, 3}, {1, 3, 2, 5});
  ASSERT_TRUE(f.ok) << f.note;
  EXPECT_NEAR(f.slope, 1.1, 1e-12);
  EXPECT_NEAR(f.intercept, 1.1, 1e-12);
  EXPECT_NEAR(f.slope_se, std::sqrt(0.27), 1e-12);
  EXPECT_NEAR(f.intercept_se, std::sqrt(0.945), 1e-12);
  EXPECT_NEAR(f.r2, 1.0 - 2.7 / 8.75, 1e-12);
  EXPECT_EQ(f.points, 4u);
  EXPECT_TRUE(f.note.empty());
}

TEST(AnalysisLine, TwoPointsAreExactWithoutStandardErrors) {
  const LineFit f = fit_line({1, 3}, {2, 6});
  ASSERT_TRUE(f.ok);
  EXPECT_DOUBLE_EQ(f.slope, 2.0);
  EXPECT_NEAR(f.intercept, 0.0, 1e-12);
  EXPECT_EQ(f.slope_se, 0.0);
  EXPECT_DOUBLE_EQ(f.r2, 1.0);
  EXPECT_TRUE(contains(f.note, "no standard errors"));
}

TEST(AnalysisLine, DegenerateInputsSayWhyAndStayFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::vector<double> x, y;
    std::string why;
  };
  for (const Case& c : {Case{{}, {}, "no points"}, Case{{2}, {5}, "one point: no line"},
                        Case{{2, 2, 2}, {1, 2, 3}, "one x"}, Case{{1, 2}, {1}, "differ in length"},
                        Case{{1, 2, 3}, {1, nan, 3}, "non-finite"}}) {
    const LineFit f = fit_line(c.x, c.y);
    EXPECT_FALSE(f.ok);
    EXPECT_TRUE(contains(f.note, c.why)) << f.note;
    EXPECT_EQ(f.slope, 0.0);
    EXPECT_EQ(f.intercept, 0.0);
    EXPECT_EQ(f.r2, 0.0);
  }
}

// ---- E-S ----

// eps = 120 MPa, zeta = 0.6, mu = 0.7: E0 = (1 - 0.42) 120 = 69.6 MPa, and the sharp
// point (S = zeta eps = 72, E = 120) lies on E = 69.6 + 0.7 S.
constexpr double kEps = 120.0, kZeta = 0.6, kMu = 0.7;

TEST(AnalysisEs, NoisyWearLineGivesBackFrictionAndIntrinsicEnergy) {
  std::vector<double> s, e;
  for (std::size_t i = 0; i < 9; ++i) {
    s.push_back(kZeta * kEps + 12.0 * static_cast<double>(i));  // sharp first, then wear
    e.push_back((1.0 - kMu * kZeta) * kEps + kMu * s.back() + 1.5 * noise(i));
  }
  const EsFit f = fit_es(s, e, 0);
  ASSERT_TRUE(f.ok) << f.note;
  EXPECT_NEAR(f.mu, kMu, 0.03);
  EXPECT_GT(f.mu_se, 0.0);
  EXPECT_LT(std::abs(f.mu - kMu), 4.0 * f.mu_se);
  EXPECT_NEAR(f.e0_mpa, 69.6, 3.0);
  EXPECT_LT(std::abs(f.e0_mpa - 69.6), 4.0 * f.e0_se_mpa);
  EXPECT_GT(f.r2, 0.99);
  EXPECT_EQ(f.points, 9u);
  ASSERT_TRUE(f.eps_mpa && f.zeta && f.eps_line_mpa);
  EXPECT_NEAR(*f.eps_mpa, kEps, 1.5);
  EXPECT_NEAR(*f.zeta, kZeta, 0.01);
  EXPECT_NEAR(*f.eps_line_mpa, kEps, 3.0);  // the line agrees with the sharp point
}

TEST(AnalysisEs, ExactLineMakesBothEpsilonsAgree) {
  const std::vector<double> s{72, 90, 110, 150};
  std::vector<double> e;
  for (double si : s) e.push_back(69.6 + kMu * si);
  const EsFit f = fit_es(s, e, 0);
  ASSERT_TRUE(f.ok && f.eps_line_mpa);
  EXPECT_NEAR(f.mu, kMu, 1e-12);
  EXPECT_NEAR(*f.eps_line_mpa, *f.eps_mpa, 1e-9);
}

TEST(AnalysisEs, SmallGroupsSaySoInsteadOfFailing) {
  const EsFit one = fit_es({72}, {120}, 0);
  EXPECT_FALSE(one.ok);
  EXPECT_EQ(one.note, "one point: no line");
  ASSERT_TRUE(one.eps_mpa && one.zeta);  // the sharp point still measures eps and zeta
  EXPECT_DOUBLE_EQ(*one.eps_mpa, 120.0);
  EXPECT_DOUBLE_EQ(*one.zeta, 0.6);
  EXPECT_FALSE(one.eps_line_mpa);

  const EsFit none = fit_es({}, {}, std::nullopt);
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.note, "no points");
  EXPECT_FALSE(none.eps_mpa);

  const EsFit same_s = fit_es({80, 80, 80}, {110, 112, 111}, std::nullopt);
  EXPECT_FALSE(same_s.ok);
  EXPECT_TRUE(contains(same_s.note, "one S")) << same_s.note;

  const EsFit bad_index = fit_es({72, 90}, {120, 132.6}, 5);
  EXPECT_TRUE(bad_index.ok);
  EXPECT_TRUE(contains(bad_index.note, "out of range")) << bad_index.note;
  EXPECT_FALSE(bad_index.eps_mpa);
}

// ---- Optimal depth of cut ----

// E = 30/d + 10 + 20 d: d* = sqrt(30/20) = 1.224745 mm, E* = 10 + 2 sqrt(600) = 58.98979 MPa.
std::vector<double> depths() {
  std::vector<double> d;
  for (int i = 0; i <= 10; ++i) d.push_back(0.5 + 0.25 * i);  // 0.5 .. 3 mm
  return d;
}

std::vector<double> curve(const std::vector<double>& d, double a, double b, double c,
                          double noise_mpa = 0.0) {
  std::vector<double> e;
  for (std::size_t i = 0; i < d.size(); ++i)
    e.push_back(a / d[i] + b + c * d[i] + noise_mpa * noise(i));
  return e;
}

TEST(AnalysisOptimalDoc, ExactCurveGivesBackItsMinimum) {
  const auto d = depths();
  const OptimalDocFit f = fit_optimal_doc(d, curve(d, 30, 10, 20));
  ASSERT_TRUE(f.ok) << f.note;
  EXPECT_EQ(f.status, OptimumStatus::minimum);
  EXPECT_EQ(f.note, "minimum");
  EXPECT_NEAR(f.a, 30.0, 1e-9);
  EXPECT_NEAR(f.b, 10.0, 1e-9);
  EXPECT_NEAR(f.c, 20.0, 1e-9);
  EXPECT_NEAR(f.doc_opt_mm, std::sqrt(1.5), 1e-10);
  EXPECT_NEAR(f.e_opt_mpa, 10.0 + 2.0 * std::sqrt(600.0), 1e-9);
  EXPECT_NEAR(f.doc_opt_se_mm, 0.0, 1e-6);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.doc_min_mm, 0.5);
  EXPECT_DOUBLE_EQ(f.doc_max_mm, 3.0);
  EXPECT_NEAR(optimal_doc_curve(f, 2.0), 30.0 / 2.0 + 10.0 + 40.0, 1e-9);
}

TEST(AnalysisOptimalDoc, NoisyCurveGivesBackItsMinimumWithinItsUncertainty) {
  const auto d = depths();
  const OptimalDocFit f = fit_optimal_doc(d, curve(d, 30, 10, 20, 0.5));
  ASSERT_EQ(f.status, OptimumStatus::minimum) << f.note;
  EXPECT_GT(f.doc_opt_se_mm, 0.0);
  EXPECT_GT(f.e_opt_se_mpa, 0.0);
  EXPECT_NEAR(f.doc_opt_mm, std::sqrt(1.5), 0.05);
  EXPECT_NEAR(f.e_opt_mpa, 10.0 + 2.0 * std::sqrt(600.0), 1.0);
  EXPECT_LT(std::abs(f.doc_opt_mm - std::sqrt(1.5)), 3.0 * f.doc_opt_se_mm);
  EXPECT_LT(std::abs(f.e_opt_mpa - 10.0 - 2.0 * std::sqrt(600.0)), 3.0 * f.e_opt_se_mpa);
}

TEST(AnalysisOptimalDoc, DeltaMethodUncertaintyMatchesTheScatterOfRepeatedFits) {
  // 2000 replicates of the curve with fresh uniform noise (sd = 0.5/sqrt3): the spread of the
  // fitted d* and E* should match the delta-method standard errors (rms over the replicates).
  const auto d = depths();
  std::mt19937 gen(7u);
  double sum_d = 0, sum_d2 = 0, sum_e = 0, sum_e2 = 0, se_d2 = 0, se_e2 = 0;
  constexpr int reps = 2000;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> e = curve(d, 30, 10, 20);
    for (double& v : e) v += 0.5 * (2.0 * static_cast<double>(gen()) / 4294967295.0 - 1.0);
    const OptimalDocFit f = fit_optimal_doc(d, e);
    ASSERT_EQ(f.status, OptimumStatus::minimum);
    sum_d += f.doc_opt_mm, sum_d2 += f.doc_opt_mm * f.doc_opt_mm;
    sum_e += f.e_opt_mpa, sum_e2 += f.e_opt_mpa * f.e_opt_mpa;
    se_d2 += f.doc_opt_se_mm * f.doc_opt_se_mm, se_e2 += f.e_opt_se_mpa * f.e_opt_se_mpa;
  }
  const auto spread = [](double s, double s2) {
    return std::sqrt(s2 / reps - s * s / reps / reps);
  };
  EXPECT_NEAR(std::sqrt(se_d2 / reps) / spread(sum_d, sum_d2), 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(se_e2 / reps) / spread(sum_e, sum_e2), 1.0, 0.1);
}

TEST(AnalysisOptimalDoc, MonotonicallyFallingDataHasNoMinimumInRange) {
  // A size-effect-like fall, not of the model's form, and the model with d* = 5.5 mm > 3 mm.
  const auto d = depths();
  std::vector<double> falling;
  for (double di : d) falling.push_back(40.0 + 100.0 / std::pow(di, 0.7));
  for (const auto& e : {falling, curve(d, 30, 10, 1)}) {
    const OptimalDocFit f = fit_optimal_doc(d, e);
    ASSERT_TRUE(f.ok) << f.note;
    EXPECT_EQ(f.status, OptimumStatus::falling_at_largest);
    EXPECT_EQ(f.note, "no minimum in range: E still falling at the largest DOC");
    EXPECT_EQ(f.doc_opt_mm, 0.0);  // no invented minimum
    EXPECT_EQ(f.e_opt_mpa, 0.0);
  }
}

TEST(AnalysisOptimalDoc, RisingAndConvexDownDataHaveNoMinimum) {
  const auto d = depths();
  const OptimalDocFit rising = fit_optimal_doc(d, curve(d, 0.5, 10, 30));  // d* = 0.13 mm
  EXPECT_EQ(rising.status, OptimumStatus::rising_from_smallest);
  EXPECT_TRUE(contains(rising.note, "rising from the smallest DOC"));
  const OptimalDocFit down = fit_optimal_doc(d, curve(d, -5, 80, -4));
  EXPECT_EQ(down.status, OptimumStatus::convex_down);
  EXPECT_EQ(down.note, "no minimum (model convex down)");
  EXPECT_TRUE(down.ok);
}

TEST(AnalysisOptimalDoc, TooFewPointsOrDepthsSaySo) {
  const OptimalDocFit empty = fit_optimal_doc({}, {});
  EXPECT_FALSE(empty.ok);
  EXPECT_EQ(empty.status, OptimumStatus::no_fit);
  EXPECT_EQ(empty.note, "needs at least 4 points (0 found)");
  EXPECT_EQ(fit_optimal_doc({1}, {70}).note, "needs at least 4 points (1 found)");
  EXPECT_EQ(fit_optimal_doc({1, 1, 2, 2}, {70, 71, 65, 66}).note,
            "needs at least 3 distinct DOC (2 found)");
  EXPECT_TRUE(contains(fit_optimal_doc({0, 1, 2, 3}, {1, 2, 3, 4}).note, "positive"));
  EXPECT_EQ(optimal_doc_curve(empty, 1.0), 0.0);
}

// ---- Optimal-specific-energy model ----

TEST(AnalysisEopt, ThetaFIs14DegreesForM18) {
  // atan(1/1.8) = 29.0546 deg, less the 15 deg back rake.
  EXPECT_NEAR(theta_f_deg(1.8, 15.0), 14.0546, 1e-4);
  EXPECT_EQ(std::round(theta_f_deg(1.8, 15.0)), 14.0);
}

EoptModel study_model(double theta_f) {
  return {68.0, {{0, 5, 46.2}, {5, 30, 31.6}, {30, 70, 24.1}}, theta_f};
}

TEST(AnalysisEopt, ReproducesTheBriefsModelNumbers) {
  // k = tan^2(45 + (phi + tf)/2). With tf = 14 exactly: k = 14.125, 6.005, 4.222 and
  // E = 68, 138.6, 168.7, 228.7, 288.7, 331.0 MPa: the brief's 68/139/169/229/289/331 after
  // rounding. With tf = 14.0546 (from M = 1.8 unrounded) the last is 331.75, which rounds to
  // 332: so the brief used tf = 14 exactly; both are within 1 MPa.
  const std::vector<double> p{0, 5, 10, 20, 30, 40};
  const std::vector<double> brief{68, 139, 169, 229, 289, 331};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(std::round(eopt_model(study_model(14.0), p[i])), brief[i]) << p[i] << " MPa";
    EXPECT_NEAR(eopt_model(study_model(theta_f_deg(1.8, 15.0)), p[i]), brief[i], 1.0);
  }
  EXPECT_NEAR(eopt_slope(46.2, 14.0), 14.1246, 1e-3);
}

TEST(AnalysisEopt, PiecewiseLinearAndContinuousAndSilentOutsideItsSegments) {
  const EoptModel m = study_model(14.0);
  const double k1 = eopt_slope(46.2, 14.0), k2 = eopt_slope(31.6, 14.0);
  EXPECT_NEAR(eopt_model(m, 2.0), 68.0 + 2.0 * k1, 1e-12);
  EXPECT_NEAR(eopt_model(m, 5.0 - 1e-9), eopt_model(m, 5.0 + 1e-9), 1e-6);
  EXPECT_NEAR(eopt_model(m, 12.0), 68.0 + 5.0 * k1 + 7.0 * k2, 1e-12);
  EXPECT_TRUE(std::isnan(eopt_model(m, -1.0)));
  EXPECT_TRUE(std::isnan(eopt_model(m, 70.5)));
  EXPECT_FALSE(std::isnan(eopt_model(m, 70.0)));
  // Any list of segments: one segment of phi = 30 and tf = 0 gives k = tan^2(60) = 3.
  EXPECT_NEAR(eopt_model({10.0, {{0, 100, 30.0}}, 0.0}, 50.0), 160.0, 1e-9);
}

// ---- Envelope ----

// A continuous three-segment envelope from known c and phi: sigma1 = 2 c sqrt(k) + k sigma3,
// k = tan^2(45 + phi/2); each segment's c follows from meeting the previous one at the break.
TEST(AnalysisEnvelope, RecoversCohesionAndFrictionFromExactMohrCircles) {
  const std::vector<double> breaks{0, 5, 30, 70}, phi{46.2, 31.6, 24.1};
  std::vector<double> cohesion{15.0}, s3, s1;
  const auto k_of = [](double phi_deg) {
    const double t = std::tan((45.0 + 0.5 * phi_deg) * std::numbers::pi / 180.0);
    return t * t;
  };
  for (std::size_t s = 0; s < 3; ++s) {
    const double k = k_of(phi[s]);
    if (s > 0) {
      const double kp = k_of(phi[s - 1]);
      const double q = 2.0 * cohesion[s - 1] * std::sqrt(kp) + (kp - k) * breaks[s];
      cohesion.push_back(q / (2.0 * std::sqrt(k)));
    }
    for (int j = s == 0 ? 0 : 1; j <= 5; ++j) {
      s3.push_back(breaks[s] + (breaks[s + 1] - breaks[s]) * j / 5.0);
      s1.push_back(2.0 * cohesion[s] * std::sqrt(k) + k * s3.back());
    }
  }
  const auto env = fit_envelope(s3, s1, breaks);
  ASSERT_EQ(env.size(), 3u);
  for (std::size_t s = 0; s < 3; ++s) {
    ASSERT_TRUE(env[s].ok) << env[s].note;
    EXPECT_NEAR(env[s].cohesion_mpa, cohesion[s], 1e-6 * cohesion[s]);
    EXPECT_NEAR(env[s].phi_deg, phi[s], 1e-6);
    EXPECT_NEAR(env[s].k, k_of(phi[s]), 1e-6);
    EXPECT_DOUBLE_EQ(env[s].sigma3_lo_mpa, breaks[s]);
  }
  EXPECT_EQ(envelope_segment_at(env, 0.0), &env[0]);
  EXPECT_EQ(envelope_segment_at(env, 5.0), &env[1]);  // [lo, hi): the break goes up
  EXPECT_EQ(envelope_segment_at(env, 70.0), &env[2]);
  EXPECT_EQ(envelope_segment_at(env, 71.0), nullptr);

  // The predictors take c and phi from the segment holding p.
  const CuttingPrediction da = detournay_atkinson(env, 15.0, 14.0, 10.0);
  ASSERT_TRUE(da.ok) << da.note;
  EXPECT_DOUBLE_EQ(da.e_mpa,
                   detournay_atkinson(env[1].cohesion_mpa, env[1].phi_deg, 15.0, 14.0, 10.0).e_mpa);
  EXPECT_TRUE(contains(cheatham_daniels(env, 15.0, 14.0, 80.0, 1.0).note, "no envelope segment"));
}

TEST(AnalysisEnvelope, SegmentWithOneTestSaysSo) {
  const auto env = fit_envelope({0, 2, 5, 20}, {74, 100, 140, 230}, {0, 5, 10, 30});
  ASSERT_EQ(env.size(), 3u);
  EXPECT_TRUE(env[0].ok);
  EXPECT_FALSE(env[1].ok);  // only the shared test at 5 MPa
  EXPECT_TRUE(contains(env[1].note, "two confinements"));
  const auto mismatched = fit_envelope({0, 2}, {74}, {0, 5});
  ASSERT_EQ(mismatched.size(), 1u);
  EXPECT_FALSE(mismatched[0].ok);
  EXPECT_TRUE(contains(mismatched[0].note, "differ in length"));
  EXPECT_TRUE(contains(detournay_atkinson(env, 15.0, 14.0, 7.0).note, "has no fit"));
}

// ---- Analytical predictors ----

// c = 20 MPa, phi = 30, wc = 15, tf = 15 (psi = wc + tf = 30), p = 10 MPa.
TEST(AnalysisPredictors, DetournayAtkinsonHandNumbers) {
  // cos 30 cos 30 = 3/4, 1 - sin 60 = 1 - sqrt3/2: the factor is 1.5 / (1 - sqrt3/2) =
  // 3 (2 + sqrt3) = 6 + 3 sqrt3 = 11.196. At p = 0, E = 20 (6 + 3 sqrt3) = 120 + 60 sqrt3 =
  // 223.923 MPa; at p = 10, c + p tan30 = 20 + 10/sqrt3, E = 223.923 + 10 (6 + 3 sqrt3)/sqrt3
  // = 223.923 + 30 + 20 sqrt3 = 288.564 MPa.
  const double r3 = std::sqrt(3.0);
  EXPECT_NEAR(detournay_atkinson(20, 30, 15, 15, 0).e_mpa, 120 + 60 * r3, 1e-9);
  EXPECT_NEAR(detournay_atkinson(20, 30, 15, 15, 10).e_mpa, 150 + 80 * r3, 1e-9);
  // wc + tf + phi >= 90 deg diverges and is refused.
  const CuttingPrediction over = detournay_atkinson(20, 46.2, 15, 30, 10);
  EXPECT_FALSE(over.ok);
  EXPECT_TRUE(contains(over.note, "diverges")) << over.note;
  EXPECT_EQ(over.e_mpa, 0.0);
  EXPECT_FALSE(detournay_atkinson(20, 60, 15, 15, 10).ok);  // exactly 90
}

TEST(AnalysisPredictors, CheathamDanielsHandNumbers) {
  // sin30 = 1/2, cos30 = sqrt3/2: tau_s = c sqrt3 + p = 20 sqrt3 + 10 = 44.641 MPa.
  // Ft = 2 tau_s Ac (sqrt3/2)/(1/2) = 2 sqrt3 tau_s Ac, Fn = 2 tau_s Ac (1/2)/(1/2) = 2 tau_s Ac.
  // Ac = 2 mm^2: Ft = 4 sqrt3 tau_s = 240 + 40 sqrt3 = 309.282 N, Fn = 4 tau_s = 178.564 N,
  // E = Ft/Ac = 120 + 20 sqrt3 = 154.641 MPa.
  const double r3 = std::sqrt(3.0);
  const CuttingPrediction cd = cheatham_daniels(20, 30, 15, 15, 10, 2.0);
  ASSERT_TRUE(cd.ok) << cd.note;
  EXPECT_NEAR(cd.ft_n, 240 + 40 * r3, 1e-9);
  EXPECT_NEAR(cd.fn_n, 80 * r3 + 40, 1e-9);
  EXPECT_NEAR(cd.e_mpa, 120 + 20 * r3, 1e-9);
  EXPECT_FALSE(cheatham_daniels(20, 30, 60, 30, 10, 2.0).ok);  // wc + tf = 90
  EXPECT_FALSE(cheatham_daniels(20, 30, 15, 15, 10, 0.0).ok);
}

// ---- Response surface ----

// E = 50 + 4 (x - 1.5)^2 + 0.02 (y - 20)^2 + 0.1 (x - 1.5)(y - 20) + shift: positive definite
// (8 * 0.04 - 0.1^2 > 0), minimum 50 at (1.5, 20). Expanded: 70 - 14 x - 0.95 y + 4 x^2 +
// 0.1 x y + 0.02 y^2.
double paraboloid(double x, double y, double x0) {
  return 50 + 4 * (x - x0) * (x - x0) + 0.02 * (y - 20) * (y - 20) + 0.1 * (x - x0) * (y - 20);
}

void grid_data(double x0, std::vector<double>& x, std::vector<double>& y, std::vector<double>& e,
               double (*f)(double, double, double)) {
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      x.push_back(0.5 + 0.5 * i);  // DOC-like 0.5..2.5
      y.push_back(10.0 * j);       // pressure-like 0..40
      e.push_back(f(x.back(), y.back(), x0));
    }
  }
}

TEST(AnalysisSurface, KnownParaboloidGivesBackItsMinimum) {
  std::vector<double> x, y, e;
  grid_data(1.5, x, y, e, paraboloid);
  const QuadraticSurfaceFit f = fit_quadratic_surface(x, y, e);
  ASSERT_TRUE(f.ok) << f.note;
  EXPECT_TRUE(f.interior);
  EXPECT_NEAR(f.x_opt, 1.5, 1e-9);
  EXPECT_NEAR(f.y_opt, 20.0, 1e-7);
  EXPECT_NEAR(f.e_opt, 50.0, 1e-9);
  const std::array<double, 6> expected{70, -14, -0.95, 4, 0.1, 0.02};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(f.coef[i], expected[i], 1e-9) << i;
  EXPECT_NEAR(quadratic_surface(f, 2.0, 30.0), paraboloid(2.0, 30.0, 1.5), 1e-9);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
}

// The lowest point of the box, by brute force.
double grid_min(const QuadraticSurfaceFit& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j)
      best = std::min(best, quadratic_surface(f, f.x_min + (f.x_max - f.x_min) * i / 400.0,
                                              f.y_min + (f.y_max - f.y_min) * j / 400.0));
  return best;
}

TEST(AnalysisSurface, MinimumOutsideTheBoxOrSaddleGoesToTheEdge) {
  std::vector<double> x, y, e;
  grid_data(4.0, x, y, e, paraboloid);  // the true minimum lies beyond x = 2.5
  const QuadraticSurfaceFit out = fit_quadratic_surface(x, y, e);
  ASSERT_TRUE(out.ok);
  EXPECT_FALSE(out.interior);
  EXPECT_NEAR(out.x_opt, 2.5, 1e-9);
  EXPECT_NEAR(out.e_opt, quadratic_surface(out, out.x_opt, out.y_opt), 1e-9);
  EXPECT_LE(out.e_opt, grid_min(out) + 1e-12);
  EXPECT_GT(out.e_opt, grid_min(out) - 1e-3);

  // Saddle 50 + (x - 1.5)^2 - 0.01 (y - 20)^2: lowest at x = 1.5 on y = 0 or 40, E = 46.
  x.clear(), y.clear(), e.clear();
  grid_data(1.5, x, y, e, [](double xi, double yi, double x0) {
    return 50 + (xi - x0) * (xi - x0) - 0.01 * (yi - 20) * (yi - 20);
  });
  const QuadraticSurfaceFit saddle = fit_quadratic_surface(x, y, e);
  EXPECT_FALSE(saddle.interior);
  EXPECT_NEAR(saddle.x_opt, 1.5, 1e-9);
  EXPECT_NEAR(std::abs(saddle.y_opt - 20.0), 20.0, 1e-9);
  EXPECT_NEAR(saddle.e_opt, 46.0, 1e-9);
}

TEST(AnalysisSurface, DegenerateDesignsSaySo) {
  EXPECT_TRUE(contains(fit_quadratic_surface({1, 2}, {1, 2}, {3, 4}).note, "at least 6"));
  const std::vector<double> line{1, 2, 3, 4, 5, 6};  // x = y: no surface across the line
  const QuadraticSurfaceFit f = fit_quadratic_surface(line, line, line);
  EXPECT_FALSE(f.ok);
  EXPECT_TRUE(contains(f.note, "full quadratic")) << f.note;
}

}  // namespace
}  // namespace rockcut
