#include <filesystem>
#include <fstream>
#include <memory>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/calibration.h"
#include "core/version.h"

namespace rockcut::cli {

namespace {

struct CalibrateArgs {
  std::string target = "lab-vosges";
  std::string dim = "3d";
  std::string start;
  std::string out;
  std::string name;
  int max_evaluations = 40;
  double goal = 0.04;
  double size_mm = 0.0;
  std::uint64_t seed = 1;
  std::string format = "table";
};

nlohmann::ordered_json evaluation_json(const CalibrationEvaluation& e) {
  return {{"a_moduli", e.a},
          {"b_strengths", e.b},
          {"c_shear", e.c},
          {"ucs_mpa", e.ucs * 1e-6},
          {"young_modulus_gpa", e.young_modulus * 1e-9},
          {"confined_peak_mpa", e.confined_peak * 1e-6},
          {"behaviour_unconfined", e.behaviour_unconfined},
          {"behaviour_confined", e.behaviour_confined},
          {"objective", e.objective},
          {"wall_s", e.wall_s}};
}

void run(const CalibrateArgs& a) {
  const OutputFormat f = parse_format(a.format);
  if (a.dim != "2d" && a.dim != "3d") throw UsageError("--dim must be 2d or 3d");
  const CalibrationTarget target = load_target(a.target);
  const std::string start_card = a.start.empty() ? "pfc-vosges-" + a.dim : a.start;
  Material start = load_material(start_card);
  if ((a.dim == "3d") != (start.dim == 3))
    throw UsageError(fmt::format("--dim {} but the starting card '{}' is {}D", a.dim, start_card,
                                 start.dim));
  CalibrationOptions o;
  o.max_evaluations = a.max_evaluations;
  o.goal = a.goal;
  o.lab.seed = a.seed;
  o.lab.size = a.size_mm * 1e-3;
  o.on_evaluation = [&](const CalibrationEvaluation& e, int n) {
    spdlog::info(
        "evaluation {}: a={:.4f} b={:.4f} c={:.4f} -> UCS {:.1f} MPa, E {:.2f} GPa, sigma1({:g}) "
        "{:.1f} MPa ({} / {}), {:.0f} s",
        n, e.a, e.b, e.c, e.ucs * 1e-6, e.young_modulus * 1e-9, target.sigma3 * 1e-6,
        e.confined_peak * 1e-6, e.behaviour_unconfined, e.behaviour_confined, e.wall_s);
  };
  const CalibrationResult r = calibrate(start, target, o);
  Material m = r.material;
  m.name = a.name.empty() ? "vosges-" + a.dim : a.name;
  m.provenance.clear();
  m.provenance["calibrated_by"] =
      fmt::format("rockcut calibrate --target {} --dim {} (rockcut {}, commit {})", a.target, a.dim,
                  kVersion, git_commit());
  m.provenance["start_card"] = start_card;
  m.provenance["target"] = fmt::format("{}: UCS {:g} MPa, E {:g} GPa, sigma1 {:g} MPa at sigma3 {:g} MPa",
                                       target.name, target.ucs * 1e-6, target.young_modulus * 1e-9,
                                       target.confined_peak * 1e-6, target.sigma3 * 1e-6);
  m.provenance["achieved"] = fmt::format(
      "UCS {:.2f} MPa, E {:.3f} GPa, sigma1 {:.2f} MPa; {} unconfined, {} confined",
      r.best.ucs * 1e-6, r.best.young_modulus * 1e-9, r.best.confined_peak * 1e-6,
      r.best.behaviour_unconfined, r.best.behaviour_confined);
  m.provenance["multipliers"] = fmt::format("moduli x{:.5f}, strengths x{:.5f}, shear x{:.5f}",
                                            r.best.a, r.best.b, r.best.c);
  m.provenance["iterations"] = std::to_string(r.history.size());
  m.provenance["optimiser"] = r.optimiser;
  const double size = o.lab.size > 0 ? o.lab.size : default_lab_size(start.dim);
  m.provenance["lab_protocol"] =
      fmt::format("specimen {:g} mm, seed {}, strain rate {:g} /s", size * 1e3, a.seed,
                  o.lab.strain_rate > 0 ? o.lab.strain_rate : default_strain_rate(start.dim, size));
  m.provenance["within_tolerance"] = r.within_tolerance ? "yes" : "no";
  const std::string out = a.out.empty() ? std::string(ROCKCUT_SOURCE_DIR) + "/results/" + m.name + ".yaml" : a.out;
  std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  {
    std::ofstream file(out + ".tmp");
    file << material_to_yaml(m);
    if (!file) throw std::runtime_error(out + ": cannot write the card");
  }
  std::filesystem::rename(out + ".tmp", out);
  nlohmann::ordered_json j;
  j["card"] = out;
  j["within_tolerance"] = r.within_tolerance;
  j["behaviour_matches"] = r.behaviour_matches;
  j["evaluations"] = r.history.size();
  j["wall_s"] = r.wall_s;
  j["best"] = evaluation_json(r.best);
  if (f == OutputFormat::Json) {
    nlohmann::ordered_json h = nlohmann::ordered_json::array();
    for (const auto& e : r.history) h.push_back(evaluation_json(e));
    j["history"] = h;
  }
  print_records(j, f);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand("calibrate", "search micro-properties that match lab targets");
  c->add_option("--target", args->target, "target set (materials/targets/) or YAML file")
      ->capture_default_str();
  c->add_option("--dim", args->dim, "2d or 3d")->capture_default_str();
  c->add_option("--start", args->start, "starting card (default pfc-vosges-<dim>)");
  c->add_option("--out", args->out, "card to write (default results/vosges-<dim>.yaml)");
  c->add_option("--name", args->name, "name of the new card (default vosges-<dim>)");
  c->add_option("--max-evaluations", args->max_evaluations, "budget of (UCS + triaxial) pairs")
      ->capture_default_str();
  c->add_option("--goal", args->goal, "stop when every relative error is below this")
      ->capture_default_str();
  c->add_option("--size-mm", args->size_mm, "lab specimen side (default: the lab default)");
  c->add_option("--seed", args->seed, "specimen seed")->capture_default_str();
  c->add_option("--format", args->format, "table | json | csv")->capture_default_str();
  c->callback([args] { run(*args); });
}

}  // namespace rockcut::cli
