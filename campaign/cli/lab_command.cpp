#include <fmt/format.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "campaign/progress.h"
#include "campaign/records.h"
#include "core/base/data_paths.h"
#include "core/lab/lab.h"
#include "core/lab/mohr_coulomb.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"

namespace rockcut::cli {

namespace {

struct LabArgs {
  std::string material = "vosges-3d";
  double sigma3_mpa = 0.0;
  std::string sigma3_list = "0,5,10,20,30,40,50,70";
  double size_mm = 0.0;
  bool reference_size = false;
  double strain_rate = 0.0;
  double max_strain = 0.025;
  std::uint64_t seed = 1;
  int threads = 0;
  int jobs = 0;
  std::string out;
  std::string format = "table";
  bool no_files = false;
  bool quiet = false;
};

void add_common(CLI::App* c, LabArgs& a) {
  c->add_option("--material", a.material, "material card: a name in materials/ or a YAML file")
      ->capture_default_str();
  c->add_option("--size-mm", a.size_mm,
                "specimen side, mm (default: 10 in 3D, 15 in 2D; see docs/lab.md)");
  c->add_flag("--reference-size", a.reference_size,
              "the study's specimen: 20 mm cube (3D) or 30 mm square (2D)");
  c->add_option("--strain-rate", a.strain_rate,
                "axial strain rate, 1/s (default: platens closing at 0.2 m/s in 3D, 0.3 m/s in 2D, "
                "which is 20 /s on the default 10 mm cube and 15 mm square)");
  c->add_option("--max-strain", a.max_strain, "ductile termination strain")->capture_default_str();
  c->add_option("--seed", a.seed, "specimen seed")->capture_default_str();
  c->add_option("--threads", a.threads, "threads (default: all cores)");
  c->add_option("--out", a.out, "folder for curves and plots (default results/lab/<run>)");
  c->add_option("--format", a.format, "table | json | csv")->capture_default_str();
  c->add_flag("--no-files", a.no_files, "write no curve or plot files");
  c->add_flag("--quiet", a.quiet, "no progress output");
}

LabOptions options_for(const LabArgs& a, const Material& m) {
  LabOptions o;
  o.size = a.reference_size ? (m.dim == 3 ? 20e-3 : 30e-3) : a.size_mm * 1e-3;
  if (o.size <= 0.0) o.size = default_lab_size(m.dim);
  o.strain_rate = a.strain_rate > 0.0 ? a.strain_rate : default_strain_rate(m.dim, o.size);
  o.max_strain = a.max_strain;
  o.seed = a.seed;
  o.threads = a.threads;
  if (a.size_mm < 0.0 || a.strain_rate < 0.0 || a.max_strain <= 0.0)
    throw UsageError("--size-mm, --strain-rate and --max-strain must be positive");
  return o;
}

std::string run_folder(const LabArgs& a, const Material& m, const LabResult& r) {
  if (!a.out.empty()) return a.out;
  std::string name = fmt::format("{}-{}", m.name, r.test);
  if (r.sigma3 > 0.0) name += fmt::format("-s3-{:g}", r.sigma3 * 1e-6);
  name += fmt::format("-{:g}mm-seed{}", r.size * 1e3, a.seed);
  return results_dir() + "/lab/" + name;
}

LabResult run_one(const LabArgs& a, const Material& m, double sigma3_mpa) {
  LabOptions o = options_for(a, m);
  o.sigma3 = sigma3_mpa * 1e6;
  std::shared_ptr<Progress> progress;
  if (!a.quiet) {
    progress = std::make_shared<Progress>(
        fmt::format("lab {} {}", sigma3_mpa > 0 ? "triaxial" : "ucs", m.name), o.max_strain,
        "strain");
    o.on_progress = [progress](double strain, double stress) {
      progress->update(strain, fmt::format("stress {:.1f} MPa", stress * 1e-6));
    };
  }
  LabResult r = run_lab_test(m, o);
  if (progress) progress->finish(fmt::format("peak {:.2f} MPa", r.peak_stress * 1e-6));
  return r;
}

void run_single(const LabArgs& a, bool triaxial) {
  const Material m = load_material(a.material);
  if (triaxial && !(a.sigma3_mpa > 0.0))
    throw UsageError("--sigma3 must be > 0 MPa for a triaxial test");
  const OutputFormat f = parse_format(a.format);
  const LabResult r = run_one(a, m, triaxial ? a.sigma3_mpa : 0.0);
  nlohmann::ordered_json j = lab_record(r, m);
  if (!a.no_files) j["files"] = write_lab_files(r, run_folder(a, m, r));
  print_records(j, f);
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      v.push_back(std::stod(item));
    } catch (const std::exception&) {
      throw UsageError("--sigma3-list: '" + item + "' is not a number");
    }
    if (v.back() < 0.0) throw UsageError("--sigma3-list: confining stresses must not be negative");
  }
  if (v.empty()) throw UsageError("--sigma3-list is empty");
  return v;
}

// A triaxial series and its piecewise Mohr-Coulomb envelope (0-5, 5-30, 30-70 MPa).
void run_envelope(const LabArgs& a) {
  const Material m = load_material(a.material);
  const OutputFormat f = parse_format(a.format);
  const std::vector<double> s3 = parse_list(a.sigma3_list);
  std::vector<LabResult> results(s3.size());
  const int jobs = a.jobs > 0 ? a.jobs : tbb::this_task_arena::max_concurrency();
  LabArgs each = a;
  each.threads = 1;  // one test per core; results do not depend on the split
  each.quiet = true;
  Progress progress(fmt::format("envelope {}", m.name), static_cast<double>(s3.size()), "tests");
  if (a.quiet) progress.set_enabled(false);
  std::mutex mu;
  std::size_t done = 0;
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::task_group g;
    for (std::size_t k = 0; k < s3.size(); ++k)
      g.run([&, k] {
        results[k] = run_one(each, m, s3[k]);
        std::lock_guard<std::mutex> lock(mu);
        progress.update(static_cast<double>(++done));
      });
    g.wait();
  });
  progress.finish();
  std::vector<double> x, y;
  nlohmann::ordered_json tests = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < s3.size(); ++k) {
    x.push_back(results[k].sigma3);
    y.push_back(results[k].peak_stress);
    nlohmann::ordered_json j = lab_record(results[k], m);
    if (!a.no_files) j["files"] = write_lab_files(results[k], run_folder(each, m, results[k]));
    tests.push_back(j);
  }
  const auto segments = fit_mohr_coulomb(x, y, {0.0, 5e6, 30e6, 70e6});
  nlohmann::ordered_json env = nlohmann::ordered_json::array();
  for (const auto& s : segments) {
    nlohmann::ordered_json j;
    j["sigma3_min_mpa"] = s.sigma3_min * 1e-6;
    j["sigma3_max_mpa"] = s.sigma3_max * 1e-6;
    j["points"] = s.points;
    if (s.note.empty()) {
      j["cohesion_mpa"] = s.cohesion * 1e-6;
      j["friction_angle_deg"] = s.friction_angle_deg;
    } else {
      j["note"] = s.note;
    }
    env.push_back(j);
  }
  if (f == OutputFormat::Json) {
    nlohmann::ordered_json out;
    out["material"] = m.name;
    out["tests"] = tests;
    out["envelope"] = env;
    print_records(out, f);
  } else {
    nlohmann::ordered_json brief = nlohmann::ordered_json::array();
    for (const auto& t : tests)
      brief.push_back({{"sigma3_mpa", t["sigma3_mpa"]},
                       {"peak_stress_mpa", t["peak_stress_mpa"]},
                       {"young_modulus_gpa", t["young_modulus_gpa"]},
                       {"behaviour", t["behaviour"]},
                       {"cracks", t["cracks_tension"].get<int>() + t["cracks_shear"].get<int>()}});
    print_records(brief, f);
    fmt::print("\n");
    print_records(env, f);
  }
}

}  // namespace

void add_lab_commands(CLI::App& app) {
  auto args = std::make_shared<LabArgs>();
  CLI::App* lab = app.add_subcommand("lab", "virtual rock-mechanics lab: UCS, triaxial, envelope");
  lab->require_subcommand(1);
  CLI::App* ucs = lab->add_subcommand("ucs", "unconfined compression test");
  add_common(ucs, *args);
  ucs->callback([args] { run_single(*args, false); });
  CLI::App* tri = lab->add_subcommand("triaxial", "confined compression test");
  add_common(tri, *args);
  tri->add_option("--sigma3", args->sigma3_mpa, "confining stress, MPa")->required();
  tri->callback([args] { run_single(*args, true); });
  CLI::App* env = lab->add_subcommand("envelope", "triaxial series and piecewise Mohr-Coulomb fit");
  add_common(env, *args);
  env->add_option("--sigma3-list", args->sigma3_list, "confining stresses, MPa, comma separated")
      ->capture_default_str();
  env->add_option("--jobs", args->jobs, "tests run side by side (default: cores)");
  env->callback([args] { run_envelope(*args); });
}

}  // namespace rockcut::cli
