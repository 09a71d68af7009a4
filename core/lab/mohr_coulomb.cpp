#include "core/lab/mohr_coulomb.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace rockcut {

void mohr_coulomb_from_line(double q, double k, double& cohesion, double& phi_deg) {
  const double sin_phi = (k - 1.0) / (k + 1.0);
  phi_deg = std::asin(sin_phi) * 180.0 / std::numbers::pi;
  cohesion = q / (2.0 * std::sqrt(k));
}

std::vector<MohrCoulombSegment> fit_mohr_coulomb(const std::vector<double>& sigma3,
                                                 const std::vector<double>& sigma1,
                                                 const std::vector<double>& breaks) {
  std::vector<MohrCoulombSegment> out;
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    MohrCoulombSegment seg;
    seg.sigma3_min = breaks[s];
    seg.sigma3_max = breaks[s + 1];
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double eps = 1e-9 * std::max(1.0, std::abs(seg.sigma3_max));
    for (std::size_t i = 0; i < sigma3.size(); ++i) {
      if (sigma3[i] < seg.sigma3_min - eps || sigma3[i] > seg.sigma3_max + eps) continue;
      n += 1;
      sx += sigma3[i];
      sy += sigma1[i];
      sxx += sigma3[i] * sigma3[i];
      sxy += sigma3[i] * sigma1[i];
    }
    seg.points = static_cast<std::size_t>(n);
    const double d = n * sxx - sx * sx;
    if (n < 2 || d <= 0.0) {
      seg.note = fmt::format("needs tests at two confinements at least in this range ({} found)",
                             seg.points);
    } else {
      seg.slope = (n * sxy - sx * sy) / d;
      seg.intercept = (sy - seg.slope * sx) / n;
      if (seg.slope <= 1.0) {
        seg.note = "strength does not grow with confinement here (slope <= 1): no friction angle";
      } else {
        mohr_coulomb_from_line(seg.intercept, seg.slope, seg.cohesion, seg.friction_angle_deg);
      }
    }
    out.push_back(seg);
  }
  return out;
}

}  // namespace rockcut
