// Calibration of the cutter-rock contact (brief section 2: its friction is not given by
// the study and sets the face friction angle, M and the E-S slope). Like the rock card's
// calibration, it fits only what the study leaves free, on a named subset of the
// reference cuts, and every other point stays held out for validation.
//
// The target's free parameter x (`fit`: the friction mu, or the pile's edge, the height
// up to which the mud loads the debris on the face, E30-E32) is found by Brent's
// minimisation (Boost.Math) of
//   J(x) = sum over the target points of ln(E/E_ref)^2 + ln(M/M_ref)^2,
// E and M the means over the target's seeds. The seeds are the same at every
// evaluation (the packing and bond strengths do not depend on the cutter contact), so
// J is one deterministic function of x and the search is reproducible. The other
// parameter stays the card's.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/cutting/cutter.h"
#include "core/cutting/cutting.h"
#include "core/rock/material.h"

namespace rockcut {

struct CuttingTargetPoint {
  double confinement = 0.0;  // Pa
  double doc = 0.0;          // m
  double e = 0.0;            // Pa, reference specific energy
  double m = 0.0;            // reference aggressiveness
};

struct CuttingTarget {
  std::string name, source, path;
  CutterParams cutter;
  std::string fidelity = "quick";
  std::string confinement_loads = kDefaultConfinementLoads;  // CutJob's, of the fitting cuts
  std::string cutter_mud = "none";                           // likewise
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  std::string fit = "friction";  // or "pile_edge" (needs the permeable-pile-centres rule)
  double friction_min = 0.0, friction_max = 0.6;
  double pile_edge_min = 0.0, pile_edge_max = 0.0;  // m, `pile_edge_range_mm`
  std::vector<CuttingTargetPoint> points;
  // The range of the fitted parameter (SI).
  double fit_min() const { return fit == "pile_edge" ? pile_edge_min : friction_min; }
  double fit_max() const { return fit == "pile_edge" ? pile_edge_max : friction_max; }
};

// materials/targets/<name>.yaml or a file; errors name the file, key and line.
CuttingTarget load_cutting_target(const std::string& name_or_path);
// Whether that target file says `kind: cutting` (lab targets have no kind).
bool is_cutting_target(const std::string& name_or_path);

struct CutterEvaluation {
  double friction = 0.0;
  double pile_edge = 0.0;    // m
  std::vector<double> e, m;  // per target point: means over the seeds
  std::vector<double> e_sd, m_sd;
  double objective = 0.0;
  double wall_s = 0.0;
};

struct CutterCalibrationOptions {
  int threads = 0;  // cuts side by side (each on one thread; results do not depend on it)
  int max_evaluations = 12;
  std::string cache_dir;
  std::function<void(const CutterEvaluation&, int)> on_evaluation;
};

struct CutterCalibrationResult {
  Material material;  // the card with the fitted parameter
  CutterEvaluation best;
  std::vector<CutterEvaluation> history;
  std::string optimiser;
  double wall_s = 0.0;
};

// J of one evaluation (exposed for tests).
double cutting_objective(const CuttingTarget& t, const std::vector<double>& e,
                         const std::vector<double>& m);

// Brent's search of the target's parameter over its range: `objective` (of the value in
// SI) is called at most max_evaluations times, the best of them is the fit (exposed for
// tests: the search must not stop before its budget on a range of a few mm).
void search_cutting_parameter(const CuttingTarget& t, int max_evaluations,
                              const std::function<double(double)>& objective);

// The card with its fitted parameter applied: x is the friction or the edge (m).
Material with_cutting_parameter(const Material& card, const CuttingTarget& t, double x);

CutterCalibrationResult calibrate_cutter_contact(const Material& card, const CuttingTarget& t,
                                                 const CutterCalibrationOptions& o);

}  // namespace rockcut
