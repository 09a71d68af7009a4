// The virtual rock-mechanics lab (brief section 4): unconfined and triaxial
// compression of a bonded specimen between frictionless rigid walls, with seating,
// servo-controlled lateral walls, quasi-static platen loading and the brittle
// (post-peak drop) and ductile (maximum strain) termination criteria.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "core/io/table_io.h"

namespace rockcut {

struct Material;

struct LabOptions {
  double size = 0.0;           // cube (3D) / square (2D) side, m; 0 = default_lab_size(dim)
  double sigma3 = 0.0;         // confining stress, Pa (0 = UCS)
  double strain_rate = 0.0;    // axial, 1/s; 0 = default_strain_rate(dim, size)
  double drop_fraction = 0.7;  // brittle stop: axial stress below this fraction of peak
  double max_strain = 0.025;   // ductile stop: axial strain
  double wall_stiffness_factor = 10.0;  // platen stiffness over the ball stiffness
  double servo_alpha = 0.5;             // fraction of the stress error the servo corrects per step
  double seating_tolerance = 0.02;      // relative stress error accepted after seating
  std::uint64_t seed = 1;
  int threads = 0;
  std::string cache_dir;  // specimen cache; empty = default
  // Called now and then with the axial strain reached and the current stress, Pa.
  std::function<void(double strain, double stress)> on_progress;
};

double default_lab_size(int dim);
// Quasi-static loading is a matter of wave transits until the peak, so the default
// holds the platens' closing speed (strain rate x size), not the strain rate: a larger
// specimen at the same strain rate is loaded faster and reads stronger (docs/lab.md).
double default_closing_speed(int dim);             // m/s
double default_strain_rate(int dim, double size);  // 1/s, size in m

struct LabResult {
  std::string test;              // "ucs" or "triaxial"
  double sigma3 = 0.0;           // Pa
  double peak_stress = 0.0;      // sigma1 at peak, Pa
  double peak_deviatoric = 0.0;  // sigma1 - sigma3 at peak, Pa
  double strain_at_peak = 0.0;
  double young_modulus = 0.0;  // Pa, tangent between 25 % and 50 % of the peak deviator
  double poisson_ratio = 0.0;  // same window
  double final_stress = 0.0;   // sigma1 when the test stopped, Pa
  std::string behaviour;       // "brittle" (post-peak drop) or "ductile" (max strain)
  std::string termination;
  std::size_t cracks_tension = 0, cracks_shear = 0;
  std::size_t cracks_tension_seating = 0, cracks_shear_seating = 0;
  std::size_t particles = 0, bonds = 0;
  double porosity = 0.0;
  double size = 0.0, strain_rate = 0.0;
  double dt = 0.0;
  std::int64_t steps = 0;
  double wall_s = 0.0;
  int threads = 0;
  std::string specimen_key;
  bool specimen_cached = false;
  Table curve;  // axial_strain, axial_stress, deviatoric_stress, lateral_strain, volumetric_strain,
                // ...
};

LabResult run_lab_test(const Material& m, const LabOptions& o);

// The cube (square) specimen a lab test of these options uses, built once and cached.
struct Specimen;
Specimen lab_specimen(const Material& m, const LabOptions& o, bool* was_cached = nullptr);
std::string lab_specimen_key(const Material& m, const LabOptions& o);
// Rough cost of a test in particle-steps (for scheduling and planning), and the balls of
// its specimen that it is made of.
double estimate_lab_particle_steps(const Material& m, const LabOptions& o);
double estimate_lab_particles(const Material& m, const LabOptions& o);

}  // namespace rockcut
