#include <fmt/format.h>

#include <memory>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/base/data_paths.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"
#include "core/rock/specimen_io.h"

namespace rockcut::cli {

namespace {

struct SpecimenArgs {
  std::string material = "vosges-3d";
  double size_mm = 0.0;
  double width_mm = 0.0, height_mm = 0.0;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string out;
  std::string format = "table";
};

void run(const SpecimenArgs& a) {
  const OutputFormat f = parse_format(a.format);
  const Material m = load_material(a.material);
  const double side = a.size_mm > 0.0 ? a.size_mm * 1e-3 : 6e-3;
  SpecimenSpec spec;
  spec.dim = m.dim;
  const double w = a.width_mm > 0.0 ? a.width_mm * 1e-3 : side;
  const double h = a.height_mm > 0.0 ? a.height_mm * 1e-3 : side;
  spec.box_hi = Vec3(side, m.dim == 3 ? w : 0.0, h);
  spec.seed = a.seed;
  GenerationReport rep;
  const Specimen s = generate_specimen(m, spec, a.threads, &rep);
  const std::string out = a.out.empty() ? results_dir() + "/specimens/" + s.key + ".h5" : a.out;
  save_specimen(s, out);
  nlohmann::ordered_json j;
  j["file"] = out;
  j["key"] = s.key;
  j["balls"] = rep.balls;
  j["bonds"] = rep.bonds;
  j["bonds_per_ball"] = 2.0 * static_cast<double>(rep.bonds) /
                        static_cast<double>(std::max<std::size_t>(1, rep.balls));
  j["floaters_removed"] = rep.floaters_removed;
  j["porosity_target"] = rep.porosity_target;
  j["porosity_after_growth"] = rep.porosity_after_growth;
  j["porosity"] = rep.porosity;
  j["seating_stress_mpa"] = rep.seating_stress * 1e-6;
  j["steps"] = rep.steps;
  j["wall_s"] = rep.wall_s;
  print_records(j, f);
}

}  // namespace

void add_specimen_command(CLI::App& app) {
  auto args = std::make_shared<SpecimenArgs>();
  CLI::App* c = app.add_subcommand("specimen", "generate a bonded specimen and save it (HDF5)");
  c->add_option("--material", args->material, "material card")->capture_default_str();
  c->add_option("--size-mm", args->size_mm, "box side, mm (default 6)");
  c->add_option("--width-mm", args->width_mm, "box width (y), mm");
  c->add_option("--height-mm", args->height_mm, "box height (z), mm");
  c->add_option("--seed", args->seed, "seed")->capture_default_str();
  c->add_option("--threads", args->threads, "threads (default: all cores)");
  c->add_option("--out", args->out, "file (default results/specimens/<key>.h5)");
  c->add_option("--format", args->format, "table | json | csv")->capture_default_str();
  c->callback([args] { run(*args); });
}

}  // namespace rockcut::cli
