#include "campaign/analysis/analysis.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/lab/mohr_coulomb.h"

namespace rockcut {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void add_note(std::string& note, const std::string& more) {
  if (more.empty()) return;
  note += note.empty() ? more : "; " + more;
}

// Empty when the columns are usable, else why not.
std::string check_columns(const std::vector<const std::vector<double>*>& columns) {
  for (const auto* c : columns) {
    if (c->size() != columns.front()->size()) {
      return fmt::format("columns differ in length ({} vs {})", columns.front()->size(), c->size());
    }
  }
  for (const auto* c : columns) {
    for (std::size_t i = 0; i < c->size(); ++i) {
      if (!std::isfinite((*c)[i])) return fmt::format("non-finite value at point {}", i);
    }
  }
  return "";
}

// True when the values all sit at one level (to rounding), so nothing can be fitted along them.
bool no_spread(const std::vector<double>& v) {
  if (v.empty()) return true;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo <= 1e-12 * std::max(std::abs(*lo), std::abs(*hi));
}

std::size_t distinct_levels(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::size_t levels = v.empty() ? 0 : 1;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i] - v[i - 1] > 1e-9 * std::max(std::abs(v[i]), std::abs(v[i - 1]))) ++levels;
  }
  return levels;
}

template <int P>
struct LeastSquares {
  Eigen::Matrix<double, P, 1> coef = Eigen::Matrix<double, P, 1>::Zero();
  // s^2 (X^T X)^-1 with s^2 = RSS / (n - P); zero without residual freedom.
  Eigen::Matrix<double, P, P> covariance = Eigen::Matrix<double, P, P>::Zero();
  double r2 = 0.0;
  bool full_rank = false;
};

// Linear least squares y ~ sum_j coef_j row_j through the normal equations (fixed size: a few
// terms, centred factors). They are scaled to a unit diagonal first so that a term's units do
// not decide the rank test.
template <int P>
LeastSquares<P> least_squares(const std::vector<std::array<double, P>>& rows,
                              const std::vector<double>& y) {
  using Vec = Eigen::Matrix<double, P, 1>;
  using Mat = Eigen::Matrix<double, P, P>;
  LeastSquares<P> ls;
  Mat ata = Mat::Zero();
  Vec aty = Vec::Zero();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Map<const Vec> r(rows[i].data());
    ata += r * r.transpose();
    aty += r * y[i];
  }
  Vec inv_scale;
  for (int j = 0; j < P; ++j) inv_scale[j] = ata(j, j) > 0.0 ? 1.0 / std::sqrt(ata(j, j)) : 1.0;
  // Cholesky of the scaled matrix. With a unit diagonal, L_jj^2 is the share of term j that
  // the earlier terms do not explain: near zero, the data cannot tell the terms apart. (Hand
  // rolled: Eigen's blocked LLT trips GCC 12's -Wmaybe-uninitialized under AVX-512.)
  const Mat scaled = inv_scale.asDiagonal() * ata * inv_scale.asDiagonal();
  Mat l = Mat::Zero();
  for (int j = 0; j < P; ++j) {
    double d = scaled(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 1e-12)) return ls;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < P; ++i) {
      double v = scaled(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / l(j, j);
    }
  }
  ls.full_rank = true;
  Mat l_inv = Mat::Zero();  // lower triangular, by forward substitution
  for (int c = 0; c < P; ++c) {
    for (int i = c; i < P; ++i) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = c; k < i; ++k) v -= l(i, k) * l_inv(k, c);
      l_inv(i, c) = v / l(i, i);
    }
  }
  const Mat inv = inv_scale.asDiagonal() * (l_inv.transpose() * l_inv) * inv_scale.asDiagonal();
  ls.coef = inv * aty;
  double mean = 0.0, rss = 0.0, tss = 0.0;
  for (double v : y) mean += v / static_cast<double>(y.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double r = y[i] - Eigen::Map<const Vec>(rows[i].data()).dot(ls.coef);
    rss += r * r;
    tss += (y[i] - mean) * (y[i] - mean);
  }
  ls.r2 = tss > 0.0 ? std::max(0.0, 1.0 - rss / tss) : 1.0;
  const std::size_t dof = rows.size() > P ? rows.size() - P : 0;
  ls.covariance = (dof > 0 ? rss / static_cast<double>(dof) : 0.0) * inv;
  return ls;
}

LineFit line_fit(const std::vector<double>& x, const std::vector<double>& y, const char* x_name) {
  LineFit f;
  f.note = check_columns({&x, &y});
  if (!f.note.empty()) return f;
  const std::size_t n = x.size();
  f.points = n;
  if (n == 0) {
    f.note = "no points";
    return f;
  }
  if (n == 1) {
    f.note = "one point: no line";
    return f;
  }
  if (no_spread(x)) {
    f.note = fmt::format("all {} points at one {} ({:g}): no line", n, x_name, x.front());
    return f;
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0, syy = 0;  // centred, so large offsets do not cancel digits
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double rss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - f.intercept - f.slope * x[i];
    rss += r * r;
  }
  f.r2 = syy > 0.0 ? std::max(0.0, 1.0 - rss / syy) : 1.0;
  if (n > 2) {
    const double s2 = rss / static_cast<double>(n - 2);
    f.slope_se = std::sqrt(s2 / sxx);
    f.intercept_se = std::sqrt(s2 * (1.0 / static_cast<double>(n) + mx * mx / sxx));
  } else {
    f.note = "two points: exact line, no standard errors";
  }
  f.ok = true;
  return f;
}

}  // namespace

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  return line_fit(x, y, "x");
}

EsFit fit_es(const std::vector<double>& s_mpa, const std::vector<double>& e_mpa,
             std::optional<std::size_t> sharp_index) {
  EsFit f;
  const LineFit line = line_fit(s_mpa, e_mpa, "S");
  f.points = line.points;
  f.note = line.note;
  if (sharp_index) {
    const std::size_t i = *sharp_index;
    if (i >= s_mpa.size() || i >= e_mpa.size()) {
      add_note(f.note, fmt::format("sharp point {} out of range ({} points)", i, s_mpa.size()));
    } else if (!std::isfinite(s_mpa[i]) || !std::isfinite(e_mpa[i]) || e_mpa[i] <= 0.0) {
      add_note(f.note, "sharp point has no positive finite E: no eps or zeta");
    } else {
      f.eps_mpa = e_mpa[i];
      f.zeta = s_mpa[i] / e_mpa[i];
    }
  }
  if (!line.ok) return f;
  f.ok = true;
  f.mu = line.slope;
  f.mu_se = line.slope_se;
  f.e0_mpa = line.intercept;
  f.e0_se_mpa = line.intercept_se;
  f.r2 = line.r2;
  if (f.zeta) {
    // E0 = (1 - mu zeta) eps; it equals the sharp E exactly when the sharp point is on the line.
    const double wear_free = 1.0 - f.mu * *f.zeta;
    if (wear_free > 1e-9) {
      f.eps_line_mpa = f.e0_mpa / wear_free;
    } else {
      add_note(f.note, "1 - mu zeta <= 0: the line implies no eps");
    }
  }
  return f;
}

const char* describe(OptimumStatus s) {
  switch (s) {
    case OptimumStatus::no_fit:
      return "no fit";
    case OptimumStatus::minimum:
      return "minimum";
    case OptimumStatus::falling_at_largest:
      return "no minimum in range: E still falling at the largest DOC";
    case OptimumStatus::rising_from_smallest:
      return "no minimum in range: E rising from the smallest DOC";
    case OptimumStatus::convex_down:
      return "no minimum (model convex down)";
  }
  return "unknown";
}

OptimalDocFit fit_optimal_doc(const std::vector<double>& doc_mm, const std::vector<double>& e_mpa) {
  OptimalDocFit f;
  f.note = check_columns({&doc_mm, &e_mpa});
  if (!f.note.empty()) return f;
  const std::size_t n = doc_mm.size();
  f.points = n;
  if (n < 4) {
    f.note = fmt::format("needs at least 4 points ({} found)", n);
    return f;
  }
  const auto [lo, hi] = std::minmax_element(doc_mm.begin(), doc_mm.end());
  if (*lo <= 0.0) {
    f.note = fmt::format("depth of cut must be positive ({:g} mm found)", *lo);
    return f;
  }
  if (const std::size_t levels = distinct_levels(doc_mm); levels < 3) {
    f.note = fmt::format("needs at least 3 distinct DOC ({} found)", levels);
    return f;
  }
  f.doc_min_mm = *lo;
  f.doc_max_mm = *hi;
  std::vector<std::array<double, 3>> rows;
  for (double d : doc_mm) rows.push_back({1.0 / d, 1.0, d});
  const LeastSquares<3> ls = least_squares<3>(rows, e_mpa);
  if (!ls.full_rank) {
    f.note = "the depths do not pin down a/d + b + c d";
    return f;
  }
  f.ok = true;
  f.a = ls.coef[0];
  f.b = ls.coef[1];
  f.c = ls.coef[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.covariance[3 * i + j] = ls.covariance(i, j);
  f.r2 = ls.r2;

  if (f.a <= 0.0 && f.c <= 0.0) {
    f.status = OptimumStatus::convex_down;
  } else if (f.c <= 0.0) {
    f.status = OptimumStatus::falling_at_largest;  // E' = -a/d^2 + c < 0 everywhere
  } else if (f.a <= 0.0) {
    f.status = OptimumStatus::rising_from_smallest;  // E' > 0 everywhere
  } else {
    const double d = std::sqrt(f.a / f.c);
    if (d > f.doc_max_mm) {
      f.status = OptimumStatus::falling_at_largest;
    } else if (d < f.doc_min_mm) {
      f.status = OptimumStatus::rising_from_smallest;
    } else {
      f.status = OptimumStatus::minimum;
      f.doc_opt_mm = d;
      f.e_opt_mpa = f.b + 2.0 * std::sqrt(f.a * f.c);
      // Delta method: gradients of d* = sqrt(a/c) and E* = b + 2 sqrt(ac) in (a, b, c).
      const Eigen::Vector3d g_doc(d / (2.0 * f.a), 0.0, -d / (2.0 * f.c));
      const Eigen::Vector3d g_e(1.0 / d, 1.0, d);
      f.doc_opt_se_mm = std::sqrt(std::max(0.0, g_doc.dot(ls.covariance * g_doc)));
      f.e_opt_se_mpa = std::sqrt(std::max(0.0, g_e.dot(ls.covariance * g_e)));
    }
  }
  f.note = describe(f.status);
  return f;
}

double optimal_doc_curve(const OptimalDocFit& fit, double doc_mm) {
  if (!fit.ok || doc_mm <= 0.0) return 0.0;
  return fit.a / doc_mm + fit.b + fit.c * doc_mm;
}

double theta_f_deg(double m, double back_rake_deg) {
  return std::atan2(1.0, m) / kDeg - back_rake_deg;
}

double eopt_slope(double phi_deg, double theta_f_deg) {
  const double t = std::tan(std::numbers::pi / 4.0 + 0.5 * (phi_deg + theta_f_deg) * kDeg);
  return t * t;
}

double eopt_model(const EoptModel& model, double p_mpa) {
  double e = model.e0_mpa;
  bool covered = false;
  for (const EoptSegment& s : model.segments) {
    covered = covered || (p_mpa >= s.p_lo_mpa && p_mpa <= s.p_hi_mpa);
    const double part = std::clamp(p_mpa - s.p_lo_mpa, 0.0, s.p_hi_mpa - s.p_lo_mpa);
    e += eopt_slope(s.phi_deg, model.theta_f_deg) * part;
  }
  return covered ? e : std::numeric_limits<double>::quiet_NaN();
}

std::vector<EnvelopeSegment> fit_envelope(const std::vector<double>& sigma3_mpa,
                                          const std::vector<double>& sigma1_mpa,
                                          const std::vector<double>& breaks_mpa) {
  constexpr double kPa = 1e6;
  const auto to_pa = [](const std::vector<double>& v) {
    std::vector<double> out(v);
    for (double& x : out) x *= kPa;
    return out;
  };
  std::vector<EnvelopeSegment> out;
  if (sigma3_mpa.size() != sigma1_mpa.size()) {
    for (std::size_t s = 0; s + 1 < breaks_mpa.size(); ++s) {
      out.push_back({.sigma3_lo_mpa = breaks_mpa[s],
                     .sigma3_hi_mpa = breaks_mpa[s + 1],
                     .note = check_columns({&sigma3_mpa, &sigma1_mpa})});
    }
    return out;
  }
  for (const MohrCoulombSegment& s :
       fit_mohr_coulomb(to_pa(sigma3_mpa), to_pa(sigma1_mpa), to_pa(breaks_mpa))) {
    EnvelopeSegment e;
    e.ok = s.note.empty();
    e.sigma3_lo_mpa = s.sigma3_min / kPa;
    e.sigma3_hi_mpa = s.sigma3_max / kPa;
    e.cohesion_mpa = s.cohesion / kPa;
    e.phi_deg = s.friction_angle_deg;
    e.q_mpa = s.intercept / kPa;
    e.k = s.slope;
    e.points = s.points;
    e.note = s.note;
    out.push_back(e);
  }
  return out;
}

const EnvelopeSegment* envelope_segment_at(const std::vector<EnvelopeSegment>& envelope,
                                           double p_mpa) {
  for (std::size_t i = 0; i < envelope.size(); ++i) {
    const EnvelopeSegment& s = envelope[i];
    const bool last = i + 1 == envelope.size();
    if (p_mpa >= s.sigma3_lo_mpa && (p_mpa < s.sigma3_hi_mpa || (last && p_mpa == s.sigma3_hi_mpa)))
      return &s;
  }
  return nullptr;
}

namespace {

std::string check_angles(double phi_deg, double psi_deg) {
  if (!(phi_deg >= 0.0 && phi_deg < 90.0))
    return fmt::format("friction angle {:g} deg outside [0, 90)", phi_deg);
  if (!(psi_deg > -90.0 && psi_deg < 90.0))
    return fmt::format("wc + tf = {:g} deg outside (-90, 90)", psi_deg);
  return "";
}

// The segment's c and phi, or why there are none.
const EnvelopeSegment* usable_segment(const std::vector<EnvelopeSegment>& envelope, double p_mpa,
                                      CuttingPrediction& out) {
  const EnvelopeSegment* s = envelope_segment_at(envelope, p_mpa);
  if (s == nullptr) {
    out.note = fmt::format("no envelope segment holds p = {:g} MPa", p_mpa);
  } else if (!s->ok) {
    out.note = fmt::format("envelope segment {:g}-{:g} MPa has no fit: {}", s->sigma3_lo_mpa,
                           s->sigma3_hi_mpa, s->note);
    s = nullptr;
  }
  return s;
}

}  // namespace

CuttingPrediction detournay_atkinson(double cohesion_mpa, double phi_deg, double back_rake_deg,
                                     double theta_f_deg, double p_mpa) {
  CuttingPrediction out;
  const double psi = back_rake_deg + theta_f_deg;
  out.note = check_angles(phi_deg, psi);
  if (!out.note.empty()) return out;
  if (psi + phi_deg >= 90.0) {
    out.note =
        fmt::format("wc + tf + phi = {:.2f} deg >= 90: Detournay-Atkinson diverges", psi + phi_deg);
    return out;
  }
  const double phi = phi_deg * kDeg;
  out.e_mpa = 2.0 * std::cos(phi) * std::cos(psi * kDeg) / (1.0 - std::sin(psi * kDeg + phi)) *
              (cohesion_mpa + p_mpa * std::tan(phi));
  out.ok = true;
  return out;
}

CuttingPrediction cheatham_daniels(double cohesion_mpa, double phi_deg, double back_rake_deg,
                                   double theta_f_deg, double p_mpa, double area_mm2) {
  CuttingPrediction out;
  const double psi = (back_rake_deg + theta_f_deg) * kDeg;
  out.note = check_angles(phi_deg, psi / kDeg);
  if (out.note.empty() && !(area_mm2 > 0.0))
    out.note = fmt::format("cut area {:g} mm^2 is not positive", area_mm2);
  if (!out.note.empty()) return out;
  const double phi = phi_deg * kDeg;
  const double tau_s =
      (cohesion_mpa * std::cos(phi) + p_mpa * std::sin(phi)) / (1.0 - std::sin(phi));
  const double wedge = 2.0 * tau_s * area_mm2 / (1.0 - std::sin(psi));
  out.ft_n = wedge * std::cos(psi);
  out.fn_n = wedge * std::sin(psi);
  out.e_mpa = out.ft_n / area_mm2;
  out.ok = true;
  return out;
}

CuttingPrediction detournay_atkinson(const std::vector<EnvelopeSegment>& envelope,
                                     double back_rake_deg, double theta_f_deg, double p_mpa) {
  CuttingPrediction out;
  const EnvelopeSegment* s = usable_segment(envelope, p_mpa, out);
  return s ? detournay_atkinson(s->cohesion_mpa, s->phi_deg, back_rake_deg, theta_f_deg, p_mpa)
           : out;
}

CuttingPrediction cheatham_daniels(const std::vector<EnvelopeSegment>& envelope,
                                   double back_rake_deg, double theta_f_deg, double p_mpa,
                                   double area_mm2) {
  CuttingPrediction out;
  const EnvelopeSegment* s = usable_segment(envelope, p_mpa, out);
  return s ? cheatham_daniels(s->cohesion_mpa, s->phi_deg, back_rake_deg, theta_f_deg, p_mpa,
                              area_mm2)
           : out;
}

QuadraticSurfaceFit fit_quadratic_surface(const std::vector<double>& x,
                                          const std::vector<double>& y,
                                          const std::vector<double>& e) {
  QuadraticSurfaceFit f;
  f.note = check_columns({&x, &y, &e});
  if (!f.note.empty()) return f;
  const std::size_t n = x.size();
  f.points = n;
  if (n < 6) {
    f.note = fmt::format("needs at least 6 points for a full quadratic ({} found)", n);
    return f;
  }
  if (no_spread(x) || no_spread(y)) {
    f.note = "a factor does not vary: no surface";
    return f;
  }
  f.x_min = *std::min_element(x.begin(), x.end());
  f.x_max = *std::max_element(x.begin(), x.end());
  f.y_min = *std::min_element(y.begin(), y.end());
  f.y_max = *std::max_element(y.begin(), y.end());
  // The box maps onto [-1, 1]^2, where the fit and the search are done.
  const double xc = 0.5 * (f.x_min + f.x_max), sx = 0.5 * (f.x_max - f.x_min);
  const double yc = 0.5 * (f.y_min + f.y_max), sy = 0.5 * (f.y_max - f.y_min);
  std::vector<std::array<double, 6>> rows;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (x[i] - xc) / sx, v = (y[i] - yc) / sy;
    rows.push_back({1.0, u, v, u * u, u * v, v * v});
  }
  const LeastSquares<6> ls = least_squares<6>(rows, e);
  if (!ls.full_rank) {
    f.note = "the points do not pin down a full quadratic (each factor needs 3 levels)";
    return f;
  }
  const Eigen::Matrix<double, 6, 1>& b = ls.coef;
  const auto g = [&b](double u, double v) {
    return b[0] + b[1] * u + b[2] * v + b[3] * u * u + b[4] * u * v + b[5] * v * v;
  };
  f.ok = true;
  f.r2 = ls.r2;
  f.coef = {b[0] - b[1] * xc / sx - b[2] * yc / sy + b[3] * xc * xc / (sx * sx) +
                b[4] * xc * yc / (sx * sy) + b[5] * yc * yc / (sy * sy),
            b[1] / sx - 2.0 * b[3] * xc / (sx * sx) - b[4] * yc / (sx * sy),
            b[2] / sy - 2.0 * b[5] * yc / (sy * sy) - b[4] * xc / (sx * sy),
            b[3] / (sx * sx),
            b[4] / (sx * sy),
            b[5] / (sy * sy)};

  double u_best = 0.0, v_best = 0.0;
  const double det = 4.0 * b[3] * b[5] - b[4] * b[4];
  if (b[3] > 0.0 && det > 0.0) {  // positive-definite Hessian: one stationary minimum
    const double u = (b[4] * b[2] - 2.0 * b[5] * b[1]) / det;
    const double v = (b[4] * b[1] - 2.0 * b[3] * b[2]) / det;
    f.interior = std::abs(u) <= 1.0 + 1e-12 && std::abs(v) <= 1.0 + 1e-12;
    if (f.interior) u_best = u, v_best = v;
  }
  if (!f.interior) {
    // Otherwise the lowest point of the box is on its edges, where E is a parabola in one
    // factor: take each edge's ends and its vertex when it is a minimum inside the edge.
    double best = std::numeric_limits<double>::infinity();
    const auto consider = [&](double u, double v) {
      if (g(u, v) < best) best = g(u, v), u_best = u, v_best = v;
    };
    for (const double side : {-1.0, 1.0}) {
      consider(side, -1.0);
      consider(side, 1.0);
      if (b[5] > 0.0) consider(side, std::clamp(-(b[2] + b[4] * side) / (2 * b[5]), -1.0, 1.0));
      if (b[3] > 0.0) consider(std::clamp(-(b[1] + b[4] * side) / (2 * b[3]), -1.0, 1.0), side);
    }
    f.note = "no minimum inside the data's box: lowest point of its edges";
  }
  f.x_opt = xc + sx * u_best;
  f.y_opt = yc + sy * v_best;
  f.e_opt = g(u_best, v_best);
  return f;
}

double quadratic_surface(const QuadraticSurfaceFit& fit, double x, double y) {
  const auto& c = fit.coef;
  return c[0] + c[1] * x + c[2] * y + c[3] * x * x + c[4] * x * y + c[5] * y * y;
}

}  // namespace rockcut
