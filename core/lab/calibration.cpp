#include "core/lab/calibration.h"

#include <fmt/format.h>
#include <oneapi/tbb/task_group.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "core/engine/specimen.h"
#include "core/rock/target_file.h"

namespace rockcut {

namespace {

double required_number(const YAML::Node& n, const std::string& key, const std::string& source) {
  const YAML::Node v = n[key];
  if (!v || !v.IsScalar())
    throw std::runtime_error(
        fmt::format("{}:{}: key '{}': missing or not a number", source, n.Mark().line + 1, key));
  try {
    return v.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(fmt::format("{}:{}:{}: key '{}': not a number", source,
                                         v.Mark().line + 1, v.Mark().column + 1, key));
  }
}

}  // namespace

CalibrationTarget load_target(const std::string& name_or_path) {
  std::string path;
  const YAML::Node root = load_target_yaml(name_or_path, "calibration target", path);
  CalibrationTarget t;
  t.name = root["name"] ? root["name"].as<std::string>() : name_or_path;
  t.source = root["source"] ? root["source"].as<std::string>() : "";
  t.ucs = required_number(root, "ucs_mpa", path) * 1e6;
  t.young_modulus = required_number(root, "young_modulus_gpa", path) * 1e9;
  t.sigma3 = required_number(root, "confined_sigma3_mpa", path) * 1e6;
  t.confined_peak = required_number(root, "confined_peak_mpa", path) * 1e6;
  if (root["tolerance"]) t.tolerance = required_number(root, "tolerance", path);
  if (root["behaviour_unconfined"])
    t.behaviour_unconfined = root["behaviour_unconfined"].as<std::string>();
  if (root["behaviour_confined"])
    t.behaviour_confined = root["behaviour_confined"].as<std::string>();
  if (!(t.ucs > 0 && t.young_modulus > 0 && t.sigma3 > 0 && t.confined_peak > t.sigma3))
    throw std::runtime_error(path +
                             ": targets must be positive and the confined peak above sigma3");
  return t;
}

Material scaled_material(const Material& start, double a, double b, double c) {
  Material m = start;
  m.contact_modulus *= a;
  m.bond_modulus *= a;
  m.bond_tensile.mean *= b;
  m.bond_tensile.std *= b;
  m.bond_shear.mean *= b * c;
  m.bond_shear.std *= b * c;
  return m;
}

namespace {

class Calibrator {
 public:
  Calibrator(const Material& start, const CalibrationTarget& t, const CalibrationOptions& o)
      : start_(start), t_(t), o_(o) {}

  CalibrationEvaluation evaluate(double a, double b, double c) {
    // NLopt starts by evaluating its initial point, which is often already known.
    for (const CalibrationEvaluation& e : history_)
      if (e.a == a && e.b == b && e.c == c) return e;
    const auto t0 = std::chrono::steady_clock::now();
    const Material m = scaled_material(start_, a, b, c);
    LabOptions ucs = o_.lab, tri = o_.lab;
    ucs.sigma3 = 0.0;
    tri.sigma3 = t_.sigma3;
    ucs.threads = tri.threads = 1;  // results do not depend on it; the two tests run side by side
    ucs.on_progress = tri.on_progress = nullptr;
    LabResult ru, rt;
    tbb::task_group g;
    g.run([&] { ru = run_lab_test(m, ucs); });
    g.run([&] { rt = run_lab_test(m, tri); });
    g.wait();
    CalibrationEvaluation e;
    e.a = a;
    e.b = b;
    e.c = c;
    e.ucs = ru.peak_stress;
    e.young_modulus = ru.young_modulus;
    e.confined_peak = rt.peak_stress;
    e.behaviour_unconfined = ru.behaviour;
    e.behaviour_confined = rt.behaviour;
    const double eu = e.ucs / t_.ucs - 1.0, ee = e.young_modulus / t_.young_modulus - 1.0,
                 ec = e.confined_peak / t_.confined_peak - 1.0;
    // A wrong brittle/ductile behaviour costs as much as a 10 % error.
    e.objective = eu * eu + ee * ee + ec * ec + (behaviour_ok(e) ? 0.0 : 0.01);
    e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    history_.push_back(e);
    if (o_.on_evaluation) o_.on_evaluation(e, static_cast<int>(history_.size()));
    if (history_.size() == 1 || e.objective < best_.objective) best_ = e;
    return e;
  }

  bool behaviour_ok(const CalibrationEvaluation& e) const {
    return e.behaviour_unconfined == t_.behaviour_unconfined &&
           e.behaviour_confined == t_.behaviour_confined;
  }

  bool good(const CalibrationEvaluation& e, double limit) const {
    return behaviour_ok(e) && std::abs(e.ucs / t_.ucs - 1.0) < limit &&
           std::abs(e.young_modulus / t_.young_modulus - 1.0) < limit &&
           std::abs(e.confined_peak / t_.confined_peak - 1.0) < limit;
  }

  CalibrationResult run() {
    const auto t0 = std::chrono::steady_clock::now();
    CalibrationResult r;
    r.target = t_;
    // Build the one specimen every evaluation shares before tests race to build it.
    lab_specimen(start_, o_.lab);
    // Start: the card as given, then the proportional scaling of E and UCS.
    const CalibrationEvaluation e0 = evaluate(1.0, 1.0, 1.0);
    // The proportional step divides by both: without them it would scale the card by inf.
    if (!(e0.young_modulus > 0.0) || !(e0.ucs > 0.0))
      throw std::runtime_error(fmt::format(
          "calibration: the start card '{}' gives no elastic response in its UCS test (UCS "
          "{:.3g} MPa, Young's modulus {:.3g} GPa: no loading stretch between 25 and 50 % of "
          "the peak), so there is nothing to scale it by. A packing seated near the rock's "
          "strength (packing.seating_stress_mpa) pushes the platens apart at the first step",
          start_.name, e0.ucs * 1e-6, e0.young_modulus * 1e-9));
    if (!good(e0, o_.goal)) {
      const double a1 = t_.young_modulus / e0.young_modulus, b1 = t_.ucs / e0.ucs;
      const CalibrationEvaluation e1 = evaluate(a1, b1, 1.0);
      if (!good(e1, o_.goal)) search(std::log(a1), std::log(b1));
    }
    r.optimiser = "NLopt LN_SBPLX (Subplex) on ln a, ln b, ln c, after a proportional scaling step";
    r.best = best_;
    r.history = history_;
    r.material = scaled_material(start_, best_.a, best_.b, best_.c);
    r.behaviour_matches = behaviour_ok(best_);
    r.within_tolerance = good(best_, t_.tolerance);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  void search(double la, double lb) {
    nlopt::opt opt(nlopt::LN_SBPLX, 3);
    opt.set_lower_bounds({-3.0, -3.0, -2.0});
    opt.set_upper_bounds({3.0, 3.0, 2.0});
    opt.set_initial_step({0.08, 0.08, 0.3});
    const int left = o_.max_evaluations - static_cast<int>(history_.size());
    if (left <= 0) return;
    opt.set_maxeval(left);
    opt.set_xtol_rel(1e-3);
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* self) {
          auto* c = static_cast<Calibrator*>(self);
          const CalibrationEvaluation e =
              c->evaluate(std::exp(x[0]), std::exp(x[1]), std::exp(x[2]));
          if (c->good(e, c->o_.goal)) throw nlopt::forced_stop();
          return e.objective;
        },
        this);
    std::vector<double> x = {la, lb, 0.0};
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const nlopt::forced_stop&) {
      // goal reached
    } catch (const nlopt::roundoff_limited&) {
      // as good as the noise of a discrete model allows
    }
  }

  Material start_;
  CalibrationTarget t_;
  CalibrationOptions o_;
  std::vector<CalibrationEvaluation> history_;
  CalibrationEvaluation best_;
};

}  // namespace

CalibrationResult calibrate(const Material& start, const CalibrationTarget& target,
                            const CalibrationOptions& options) {
  Calibrator c(start, target, options);
  return c.run();
}

}  // namespace rockcut
