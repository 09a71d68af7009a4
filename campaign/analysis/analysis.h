// The numbers behind the study's summaries (brief section 6): E-S lines, optimal depth of
// cut, the optimal-specific-energy model, the Mohr-Coulomb envelope and the analytical
// predictors, plus a two-factor response surface. Pure numerics: no database, no I/O.
//
// Units are engineering ones throughout this layer: stresses and specific energies in MPa,
// depths of cut in mm, areas in mm^2 (so MPa * mm^2 = N), angles in degrees. A fit that
// cannot be made says why in `note` with ok = false; nothing here throws on bad data, and
// the numeric fields of a failed fit stay 0 rather than NaN.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace rockcut {

// ---- Straight line ----------------------------------------------------------------------

struct LineFit {
  bool ok = false;
  double slope = 0.0, intercept = 0.0;
  double slope_se = 0.0, intercept_se = 0.0;  // 0 with two points (no residual freedom)
  double r2 = 0.0;
  std::size_t points = 0;
  std::string note;  // why no fit, or a caveat (two points: no standard errors)
};

// Ordinary least squares y = intercept + slope x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// ---- E-S diagram (Detournay & Defourny 1992) -----------------------------------------------

// Points of one (rock, DOC, confinement) group with growing wear: E = E0 + mu S with
// E0 = (1 - mu zeta) eps. The sharp-cutter point gives eps = E_sharp, zeta = S_sharp/E_sharp.
struct EsFit {
  bool ok = false;                       // the line was fitted
  double mu = 0.0, mu_se = 0.0;          // slope: cutter-rock friction coefficient
  double e0_mpa = 0.0, e0_se_mpa = 0.0;  // intercept
  double r2 = 0.0;
  std::size_t points = 0;
  std::optional<double> eps_mpa;       // intrinsic specific energy (sharp point)
  std::optional<double> zeta;          // S/E of the sharp cutter
  std::optional<double> eps_line_mpa;  // E0 / (1 - mu zeta): eps implied by the line
  std::string note;
};

// s_mpa, e_mpa: drag and specific energy of each point; sharp_index: the sharp cutter's point,
// if the group has one (eps and zeta are reported even when the line cannot be fitted).
EsFit fit_es(const std::vector<double>& s_mpa, const std::vector<double>& e_mpa,
             std::optional<std::size_t> sharp_index);

// ---- Optimal depth of cut ----------------------------------------------------------------

// E(d) = a/d + b + c d: the a/d term is the fixed cost of crushing and friction that a thin
// cut spreads over little rock, the c d term the cost that grows with depth (chip
// confinement, bigger crushed zone). It is linear in (a, b, c) and its one stationary point,
// d* = sqrt(a/c), is a minimum when a > 0 and c > 0, with E* = b + 2 sqrt(a c).
enum class OptimumStatus {
  no_fit,              // too few points, see note
  minimum,             // d* lies inside [min DOC, max DOC]
  falling_at_largest,  // E still falls at the largest DOC
  rising_from_smallest,
  convex_down,  // a <= 0 and c <= 0: no minimum anywhere
};
const char* describe(OptimumStatus s);

struct OptimalDocFit {
  bool ok = false;  // the curve was fitted (the status may still be "no minimum")
  OptimumStatus status = OptimumStatus::no_fit;
  double a = 0.0, b = 0.0, c = 0.0;    // MPa mm, MPa, MPa/mm
  std::array<double, 9> covariance{};  // of (a, b, c), row-major
  double r2 = 0.0;
  std::size_t points = 0;
  double doc_min_mm = 0.0, doc_max_mm = 0.0;  // the data's range
  // Set only for status == minimum; uncertainties by the delta method from the covariance.
  double doc_opt_mm = 0.0, doc_opt_se_mm = 0.0;
  double e_opt_mpa = 0.0, e_opt_se_mpa = 0.0;
  std::string note;
};

// Needs >= 4 points at >= 3 distinct, positive depths (so one residual degree of freedom).
OptimalDocFit fit_optimal_doc(const std::vector<double>& doc_mm, const std::vector<double>& e_mpa);

// The fitted curve, for plotting (0 for a fit that failed or doc_mm <= 0).
double optimal_doc_curve(const OptimalDocFit& fit, double doc_mm);

// ---- Optimal-specific-energy model (brief section 6) -------------------------------------

// Apparent cutter-face friction angle theta_f = atan(1/M) - omega_c (M > 0).
double theta_f_deg(double m, double back_rake_deg);

struct EoptSegment {
  double p_lo_mpa = 0.0, p_hi_mpa = 0.0;
  double phi_deg = 0.0;  // the synthetic rock's friction angle on this range
};

struct EoptModel {
  double e0_mpa = 0.0;                // E_opt at the first segment's p_lo
  std::vector<EoptSegment> segments;  // ascending, contiguous
  double theta_f_deg = 0.0;
};

// Passive-wedge coefficient of a segment: k = tan^2(pi/4 + (phi + theta_f)/2).
double eopt_slope(double phi_deg, double theta_f_deg);

// E_opt(p) = E0 + sum over the segments below p of k_i times the part of [p_lo, p_hi] under p:
// piecewise linear and continuous. Quiet NaN outside the segments, so a plot shows a gap
// rather than an extrapolation.
double eopt_model(const EoptModel& model, double p_mpa);

// ---- Mohr-Coulomb envelope ---------------------------------------------------------------

struct EnvelopeSegment {
  bool ok = false;
  double sigma3_lo_mpa = 0.0, sigma3_hi_mpa = 0.0;
  double cohesion_mpa = 0.0, phi_deg = 0.0;
  double q_mpa = 0.0, k = 0.0;  // sigma1 = q + k sigma3
  std::size_t points = 0;
  std::string note;
};

// Wraps core's fit_mohr_coulomb (which works in Pa) in MPa.
std::vector<EnvelopeSegment> fit_envelope(const std::vector<double>& sigma3_mpa,
                                          const std::vector<double>& sigma1_mpa,
                                          const std::vector<double>& breaks_mpa);

// The segment whose [lo, hi) holds p (the last one also holds its hi), or nullptr.
const EnvelopeSegment* envelope_segment_at(const std::vector<EnvelopeSegment>& envelope,
                                           double p_mpa);

// ---- Analytical predictors ---------------------------------------------------------------

struct CuttingPrediction {
  bool ok = false;
  double e_mpa = 0.0;             // specific energy Ft / Ac
  double ft_n = 0.0, fn_n = 0.0;  // Cheatham & Daniels only: forces on area Ac
  std::string note;               // why no prediction
};

// Detournay & Atkinson (2000), no pore pressure:
// E = 2 cos phi cos(wc + tf) / (1 - sin(wc + tf + phi)) [c + p tan phi]; refuses
// wc + tf + phi >= 90 deg, where it diverges.
CuttingPrediction detournay_atkinson(double cohesion_mpa, double phi_deg, double back_rake_deg,
                                     double theta_f_deg, double p_mpa);

// Cheatham & Daniels (1979): tau_s = (c cos phi + p sin phi) / (1 - sin phi),
// Ft = 2 tau_s Ac cos(wc + tf) / (1 - sin(wc + tf)), Fn the same with sin(wc + tf).
CuttingPrediction cheatham_daniels(double cohesion_mpa, double phi_deg, double back_rake_deg,
                                   double theta_f_deg, double p_mpa, double area_mm2);

// The same, with c and phi from the envelope segment that holds p.
CuttingPrediction detournay_atkinson(const std::vector<EnvelopeSegment>& envelope,
                                     double back_rake_deg, double theta_f_deg, double p_mpa);
CuttingPrediction cheatham_daniels(const std::vector<EnvelopeSegment>& envelope,
                                   double back_rake_deg, double theta_f_deg, double p_mpa,
                                   double area_mm2);

// ---- Two-factor response surface -------------------------------------------------------

// E = c0 + c1 x + c2 y + c3 x^2 + c4 x y + c5 y^2 by least squares (fitted on centred and
// scaled factors for conditioning, reported in the factors' own units).
struct QuadraticSurfaceFit {
  bool ok = false;
  std::array<double, 6> coef{};
  double r2 = 0.0;
  std::size_t points = 0;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // the data's bounding box
  // Lowest E in the box: the stationary point when it is a minimum inside the box,
  // otherwise the lowest point of the box's edges.
  double x_opt = 0.0, y_opt = 0.0, e_opt = 0.0;
  bool interior = false;
  std::string note;
};

QuadraticSurfaceFit fit_quadratic_surface(const std::vector<double>& x,
                                          const std::vector<double>& y,
                                          const std::vector<double>& e);

double quadratic_surface(const QuadraticSurfaceFit& fit, double x, double y);

}  // namespace rockcut
