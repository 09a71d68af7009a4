// Mohr-Coulomb envelope from triaxial peaks: on each confinement segment fit
// sigma1 = q + k sigma3, with k = tan^2(45 + phi/2) and q = 2 c sqrt(k).
#pragma once

#include <string>
#include <vector>

namespace rockcut {

struct MohrCoulombSegment {
  double sigma3_min = 0.0, sigma3_max = 0.0;  // Pa
  double cohesion = 0.0;                      // c, Pa
  double friction_angle_deg = 0.0;            // phi
  double intercept = 0.0;                     // q (the segment's "UCS"), Pa
  double slope = 0.0;                         // k
  std::size_t points = 0;
  std::string note;  // why a segment could not be fitted
};

// Least-squares fit of each segment to the (sigma3, sigma1) points inside it
// (ends inclusive, so neighbouring segments share their boundary test).
std::vector<MohrCoulombSegment> fit_mohr_coulomb(const std::vector<double>& sigma3,
                                                 const std::vector<double>& sigma1,
                                                 const std::vector<double>& breaks);

// c and phi from a line sigma1 = q + k sigma3 (k > 1).
void mohr_coulomb_from_line(double q, double k, double& cohesion, double& phi_deg);

}  // namespace rockcut
