#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/base/data_paths.h"
#include "core/base/version.h"
#include "core/cutting/cutter_calibration.h"
#include "core/io/file_publish.h"
#include "core/lab/calibration.h"
#include "core/rock/specimen_generation.h"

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

void write_card(const Material& m, const std::string& out) {
  std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  write_text_file(out, material_to_yaml(m), "rockcut calibrate");
}

nlohmann::ordered_json cutter_evaluation_json(const CuttingTarget& t, const CutterEvaluation& e) {
  nlohmann::ordered_json j;
  j["friction"] = e.friction;
  if (t.fit == "pile_edge") j["pile_edge_mm"] = e.pile_edge * 1e3;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const std::string at =
        fmt::format("p{:g}_doc{:g}", t.points[i].confinement * 1e-6, t.points[i].doc * 1e3);
    j["e_mpa_" + at] = e.e[i] * 1e-6;
    j["m_" + at] = e.m[i];
  }
  j["objective"] = e.objective;
  j["wall_s"] = e.wall_s;
  return j;
}

// `--target` of kind cutting: the cutter-rock friction of a calibrated rock card, or the
// pile's edge, fitted on the target's reference points (core/cutting/cutter_calibration.h).
void run_cutting(const CalibrateArgs& a, OutputFormat f) {
  const CuttingTarget t = load_cutting_target(a.target);
  const std::string start_card = a.start.empty() ? "vosges-" + a.dim : a.start;
  const Material start = load_material(start_card);
  // A 2D card cuts with the 2D (polyline) cutter and a 3D card with a 3D one.
  const int cutter_dim = t.cutter.shape == "polyline2d" ? 2 : 3;
  if (start.dim != cutter_dim)
    throw UsageError(fmt::format("--target {}: its cutter '{}' is {}D but the card '{}' is {}D",
                                 a.target, t.cutter.shape, cutter_dim, start_card, start.dim));
  CutterCalibrationOptions o;
  o.max_evaluations = std::min(a.max_evaluations, 20);
  // The evaluations cut the same specimens: packed once, as a campaign's jobs share them.
  o.cache_dir = default_specimen_cache_dir();
  const bool edge = t.fit == "pile_edge";
  o.on_evaluation = [&](const CutterEvaluation& e, int n) {
    std::string pts;
    for (std::size_t i = 0; i < t.points.size(); ++i)
      pts += fmt::format("; {:g} MPa {:g} mm: E {:.0f} MPa (ref {:.0f}), M {:.2f} (ref {:.2f})",
                         t.points[i].confinement * 1e-6, t.points[i].doc * 1e3, e.e[i] * 1e-6,
                         t.points[i].e * 1e-6, e.m[i], t.points[i].m);
    spdlog::info("evaluation {}: {} {:.4f}{} -> J {:.4f}{}, {:.0f} s", n,
                 edge ? "pile edge" : "friction", edge ? e.pile_edge * 1e3 : e.friction,
                 edge ? " mm" : "", e.objective, pts, e.wall_s);
  };
  const CutterCalibrationResult r = calibrate_cutter_contact(start, t, o);
  Material m = r.material;
  if (!a.name.empty()) m.name = a.name;
  std::string seeds;
  for (auto s : t.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
  // The edge's provenance sits beside the friction's: the card keeps both fits.
  const std::string key = edge ? "pile_edge_" : "cutter_";
  m.provenance[key + "calibrated_by"] =
      fmt::format("rockcut calibrate --target {} --start {} (rockcut {}, commit {})", a.target,
                  start_card, kVersion, git_commit());
  m.provenance[key + "target"] = fmt::format("{}: {}", t.name, t.source);
  std::string achieved;
  for (std::size_t i = 0; i < t.points.size(); ++i)
    achieved += fmt::format(
        "{}{:g} MPa / {:g} mm: E {:.1f} +- {:.1f} MPa (ref {:g}), M {:.3f} +- {:.3f} (ref {:g})",
        i ? "; " : "", t.points[i].confinement * 1e-6, t.points[i].doc * 1e3, r.best.e[i] * 1e-6,
        r.best.e_sd[i] * 1e-6, t.points[i].e * 1e-6, r.best.m[i], r.best.m_sd[i], t.points[i].m);
  m.provenance[key + "achieved"] = achieved + fmt::format(" (mean +- sd over seeds {})", seeds);
  m.provenance[key + "protocol"] =
      fmt::format(
          "fidelity {}, seeds {}, {} {} cutter, back rake {:g}, side rake {:g}, mud loads {}, "
          "mud on the cutter {}; {} evaluations; {}",
          t.fidelity, seeds, t.cutter.edge, t.cutter.shape, t.cutter.back_rake_deg,
          t.cutter.side_rake_deg, t.confinement_loads, t.cutter_mud, r.history.size(),
          r.optimiser) +
      (edge ? fmt::format(" in [{:g}, {:g}] mm, the friction held at the card's {:g}",
                          t.pile_edge_min * 1e3, t.pile_edge_max * 1e3, start.cutter_friction)
            : fmt::format(" in [{:g}, {:g}]", t.friction_min, t.friction_max));
  const std::string out = a.out.empty() ? results_dir() + "/" + m.name + ".yaml" : a.out;
  write_card(m, out);
  nlohmann::ordered_json j;
  j["card"] = out;
  j["friction"] = r.best.friction;
  if (edge) j["pile_edge_mm"] = r.best.pile_edge * 1e3;
  j["evaluations"] = r.history.size();
  j["wall_s"] = r.wall_s;
  j["best"] = cutter_evaluation_json(t, r.best);
  if (f == OutputFormat::Json) {
    nlohmann::ordered_json h = nlohmann::ordered_json::array();
    for (const auto& e : r.history) h.push_back(cutter_evaluation_json(t, e));
    j["history"] = h;
  }
  print_records(j, f);
}

void run(const CalibrateArgs& a) {
  const OutputFormat f = parse_format(a.format);
  if (is_cutting_target(a.target)) return run_cutting(a, f);
  if (a.dim != "2d" && a.dim != "3d") throw UsageError("--dim must be 2d or 3d");
  const CalibrationTarget target = load_target(a.target);
  const std::string start_card = a.start.empty() ? "pfc-vosges-" + a.dim : a.start;
  Material start = load_material(start_card);
  if ((a.dim == "3d") != (start.dim == 3))
    throw UsageError(
        fmt::format("--dim {} but the starting card '{}' is {}D", a.dim, start_card, start.dim));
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
  m.provenance["target"] =
      fmt::format("{}: UCS {:g} MPa, E {:g} GPa, sigma1 {:g} MPa at sigma3 {:g} MPa", target.name,
                  target.ucs * 1e-6, target.young_modulus * 1e-9, target.confined_peak * 1e-6,
                  target.sigma3 * 1e-6);
  m.provenance["achieved"] =
      fmt::format("UCS {:.2f} MPa, E {:.3f} GPa, sigma1 {:.2f} MPa; {} unconfined, {} confined",
                  r.best.ucs * 1e-6, r.best.young_modulus * 1e-9, r.best.confined_peak * 1e-6,
                  r.best.behaviour_unconfined, r.best.behaviour_confined);
  m.provenance["multipliers"] =
      fmt::format("moduli x{:.5f}, strengths x{:.5f}, shear x{:.5f}", r.best.a, r.best.b, r.best.c);
  m.provenance["iterations"] = std::to_string(r.history.size());
  m.provenance["optimiser"] = r.optimiser;
  const double size = o.lab.size > 0 ? o.lab.size : default_lab_size(start.dim);
  m.provenance["lab_protocol"] =
      fmt::format("specimen {:g} mm, seed {}, strain rate {:g} /s", size * 1e3, a.seed,
                  o.lab.strain_rate > 0 ? o.lab.strain_rate : default_strain_rate(start.dim, size));
  m.provenance["within_tolerance"] = r.within_tolerance ? "yes" : "no";
  const std::string out = a.out.empty() ? results_dir() + "/" + m.name + ".yaml" : a.out;
  write_card(m, out);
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
  CLI::App* c = app.add_subcommand(
      "calibrate",
      "search micro-properties that match lab targets, or the cutter-rock friction (or the "
      "pile's edge) that matches reference cuts (--target cutting-vosges)");
  c->add_option("--target", args->target,
                "target set (materials/targets/) or YAML file: lab-vosges, or cutting-vosges (the "
                "cutter contact of the --start card, default vosges-<dim>)")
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
