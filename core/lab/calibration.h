// Automatic calibration of the micro-properties against lab targets (brief section
// 4): a derivative-free search (NLopt) over three multipliers of the starting card:
//   a scales both moduli (Ec, Eb)           -> Young's modulus
//   b scales both bond strengths (σc, τc)   -> UCS
//   c scales the shear strength only (τc)   -> confined strength σ1(σ3)
// In a rate-independent BPM, E is proportional to a and the UCS to b at fixed shape,
// so the search starts from that scaling and NLopt only has the interactions to find.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/lab/lab.h"
#include "core/rock/material.h"

namespace rockcut {

struct CalibrationTarget {
  std::string name;
  std::string source;
  double ucs = 0.0;            // Pa
  double young_modulus = 0.0;  // Pa
  double sigma3 = 0.0;         // Pa, confining stress of the triaxial target
  double confined_peak = 0.0;  // Pa, sigma1 at sigma3
  double tolerance = 0.10;     // accepted relative error on each
  std::string behaviour_unconfined = "brittle";
  std::string behaviour_confined = "ductile";
};

// A shipped target set by name (materials/targets/<name>.yaml) or a YAML file.
CalibrationTarget load_target(const std::string& name_or_path);

struct CalibrationEvaluation {
  double a = 1.0, b = 1.0, c = 1.0;
  double ucs = 0.0, young_modulus = 0.0, confined_peak = 0.0;
  std::string behaviour_unconfined, behaviour_confined;
  double objective = 0.0;
  double wall_s = 0.0;
};

struct CalibrationOptions {
  LabOptions lab;  // specimen size, rate, seed; threads = evaluations in parallel
  int max_evaluations = 40;
  double goal = 0.04;  // stop once every error is below this (inside the tolerance)
  std::function<void(const CalibrationEvaluation&, int)> on_evaluation;
};

struct CalibrationResult {
  Material material;
  CalibrationTarget target;
  CalibrationEvaluation best;
  std::vector<CalibrationEvaluation> history;
  bool within_tolerance = false;
  bool behaviour_matches = false;
  std::string optimiser;
  double wall_s = 0.0;
};

// The card after applying the multipliers (a, b, c) to `start`.
Material scaled_material(const Material& start, double a, double b, double c);

CalibrationResult calibrate(const Material& start, const CalibrationTarget& target,
                            const CalibrationOptions& options);

}  // namespace rockcut
