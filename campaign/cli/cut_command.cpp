#include <filesystem>
#include <memory>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "campaign/progress.h"
#include "campaign/records.h"
#include "core/cutting.h"
#include "core/material.h"

namespace rockcut::cli {

namespace {

// Every job parameter, as flags and as job-file keys (the same names with '_').
struct CutArgs {
  std::string job_file;
  std::string dim = "3d";
  std::string material;
  std::string cutter = "circular";
  std::string edge = "sharp";
  double chamfer_angle_deg = 45.0;
  double chamfer_length_mm = 0.5;
  double wearflat_mm = 0.0;
  double doc_mm = 1.0;
  double back_rake_deg = 15.0;
  double side_rake_deg = 0.0;
  double velocity_m_s = 1.0;
  double confinement_mpa = 0.0;
  double cut_length_mm = 0.0;
  double block_width_mm = 0.0;
  std::string fidelity = "quick";
  std::uint64_t seed = 1;
  int threads = 0;
  std::vector<CutPass> passes;
  std::string out;
  bool snapshots = false;
  bool no_files = false;
  bool quiet = false;
  std::string format = "table";
};

std::string where(const std::string& file, const YAML::Node& n, const std::string& key) {
  return fmt::format("{}:{}:{}: key '{}'", file, n.Mark().line + 1, n.Mark().column + 1, key);
}

template <class T>
T scalar(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) throw UsageError(where(file, n, key) + ": expected a single value");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw UsageError(where(file, n, key) + ": '" + n.Scalar() + "' is not a valid value");
  }
}

// A job file names the same parameters as the flags; unknown keys are refused so a
// typo cannot silently fall back to a default.
void read_job_file(CutArgs& a) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(a.job_file);
  } catch (const YAML::BadFile&) {
    throw UsageError(a.job_file + ": cannot read the job file");
  } catch (const YAML::Exception& e) {
    throw UsageError(fmt::format("{}:{}:{}: YAML syntax error: {}", a.job_file, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw UsageError(a.job_file + ": a job file is a map of parameters");
  const std::string& f = a.job_file;
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node v = kv.second;
    if (!seen.insert(key).second) throw UsageError(where(f, kv.first, key) + ": given twice");
    if (key == "dim") a.dim = scalar<std::string>(f, v, key);
    else if (key == "material") a.material = scalar<std::string>(f, v, key);
    else if (key == "cutter") a.cutter = scalar<std::string>(f, v, key);
    else if (key == "edge") a.edge = scalar<std::string>(f, v, key);
    else if (key == "chamfer_angle_deg") a.chamfer_angle_deg = scalar<double>(f, v, key);
    else if (key == "chamfer_length_mm") a.chamfer_length_mm = scalar<double>(f, v, key);
    else if (key == "wearflat_mm") a.wearflat_mm = scalar<double>(f, v, key);
    else if (key == "doc_mm") a.doc_mm = scalar<double>(f, v, key);
    else if (key == "back_rake_deg") a.back_rake_deg = scalar<double>(f, v, key);
    else if (key == "side_rake_deg") a.side_rake_deg = scalar<double>(f, v, key);
    else if (key == "velocity_m_s") a.velocity_m_s = scalar<double>(f, v, key);
    else if (key == "confinement_mpa") a.confinement_mpa = scalar<double>(f, v, key);
    else if (key == "cut_length_mm") a.cut_length_mm = scalar<double>(f, v, key);
    else if (key == "block_width_mm") a.block_width_mm = scalar<double>(f, v, key);
    else if (key == "fidelity") a.fidelity = scalar<std::string>(f, v, key);
    else if (key == "seed") a.seed = scalar<std::uint64_t>(f, v, key);
    else if (key == "snapshots") a.snapshots = scalar<bool>(f, v, key);
    else if (key == "out") a.out = scalar<std::string>(f, v, key);
    else if (key == "passes") {
      if (!v.IsSequence()) throw UsageError(where(f, v, key) + ": expected a list of passes");
      for (std::size_t i = 0; i < v.size(); ++i) {
        CutPass p;
        const YAML::Node e = v[i];
        if (!e.IsMap()) throw UsageError(where(f, e, key) + ": each pass is a map (doc_mm, offset_mm)");
        for (const auto& pk : e) {
          const std::string k2 = pk.first.as<std::string>();
          const std::string full = fmt::format("passes[{}].{}", i, k2);
          if (k2 == "doc_mm") p.doc = scalar<double>(f, pk.second, full) * 1e-3;
          else if (k2 == "offset_mm") p.y_offset = scalar<double>(f, pk.second, full) * 1e-3;
          else throw UsageError(where(f, pk.first, full) + ": unknown key (doc_mm, offset_mm)");
        }
        a.passes.push_back(p);
      }
    } else {
      throw UsageError(where(f, kv.first, key) + ": unknown job parameter");
    }
  }
}

CutJob job_from(const CutArgs& a) {
  if (a.dim != "2d" && a.dim != "3d") throw UsageError("--dim must be 2d or 3d");
  CutJob job;
  const std::string card = a.material.empty() ? "vosges-" + a.dim : a.material;
  job.material = load_material(card);
  if ((job.material.dim == 3) != (a.dim == "3d"))
    throw UsageError(fmt::format("material '{}' is {}D but the job is {}", card, job.material.dim, a.dim));
  job.cutter.shape = a.dim == "2d" && a.cutter == "circular" ? "polyline2d" : a.cutter;
  job.cutter.edge = a.edge;
  if (job.cutter.shape == "rectangular") job.cutter.thickness = 10e-3;  // the study's 10 x 10 mm
  job.cutter.chamfer_angle_deg = a.chamfer_angle_deg;
  job.cutter.chamfer_length = a.chamfer_length_mm * 1e-3;
  job.cutter.wearflat_length = a.wearflat_mm * 1e-3;
  if (a.edge == "blunt" && a.wearflat_mm <= 0.0)
    throw UsageError("a blunt cutter needs --wearflat-mm > 0");
  job.cutter.back_rake_deg = a.back_rake_deg;
  job.cutter.side_rake_deg = a.side_rake_deg;
  job.passes = a.passes.empty() ? std::vector<CutPass>{CutPass{a.doc_mm * 1e-3, 0.0}} : a.passes;
  job.velocity = a.velocity_m_s;
  job.confinement = a.confinement_mpa * 1e6;
  job.fidelity = a.fidelity;
  job.cut_length = a.cut_length_mm * 1e-3;
  job.block_width = a.block_width_mm * 1e-3;
  job.seed = a.seed;
  job.threads = a.threads;
  try {
    validate_job(job);
  } catch (const std::invalid_argument& e) {
    throw UsageError(a.job_file.empty() ? e.what() : a.job_file + ": " + e.what());
  }
  return job;
}

void run(CutArgs a) {
  if (!a.job_file.empty()) read_job_file(a);
  const OutputFormat f = parse_format(a.format);
  CutJob job = job_from(a);
  std::string dir = a.out;
  if (dir.empty())
    dir = std::string(ROCKCUT_SOURCE_DIR) +
          fmt::format("/results/cut/{}-{}-{}-doc{:g}-p{:g}-{}-seed{}", job.material.name,
                      job.cutter.shape, job.cutter.edge, job.passes[0].doc * 1e3,
                      a.confinement_mpa, job.fidelity, job.seed);
  if (a.snapshots) job.snapshot_dir = dir + "/snapshots";
  std::shared_ptr<Progress> progress;
  if (!a.quiet) {
    progress = std::make_shared<Progress>("cut", 1.0, "of the cut");
    job.on_progress = [progress](int pass, double done, double total) {
      progress->update(done / total, fmt::format("pass {}, {:.2f} of {:.2f} mm", pass, done * 1e3, total * 1e3));
    };
  }
  const CutResult r = run_cut(job);
  if (progress) progress->finish();
  nlohmann::ordered_json j = cut_record(job, r);
  if (!a.no_files) {
    j["files"] = write_cut_files(job, r, dir);
    if (a.snapshots) j["snapshots"] = job.snapshot_dir;
  }
  print_records(j, f);
}

}  // namespace

void add_cut_command(CLI::App& app) {
  auto a = std::make_shared<CutArgs>();
  CLI::App* c = app.add_subcommand("cut", "one linear cutting test (flags or a job file)");
  c->add_option("job", a->job_file, "job file (YAML) with the same parameters as the flags")
      ->check(CLI::ExistingFile);
  c->add_option("--dim", a->dim, "2d or 3d")->capture_default_str();
  c->add_option("--material", a->material, "material card (default vosges-<dim>)");
  c->add_option("--cutter", a->cutter, "circular | rectangular (3D); 2D uses polyline2d")
      ->capture_default_str();
  c->add_option("--edge", a->edge, "sharp | chamfered | blunt")->capture_default_str();
  c->add_option("--chamfer-angle-deg", a->chamfer_angle_deg, "chamfer angle")->capture_default_str();
  c->add_option("--chamfer-length-mm", a->chamfer_length_mm, "chamfer length")->capture_default_str();
  c->add_option("--wearflat-mm", a->wearflat_mm, "wear flat length (blunt)");
  c->add_option("--doc-mm", a->doc_mm, "depth of cut")->capture_default_str();
  c->add_option("--back-rake-deg", a->back_rake_deg, "back rake")->capture_default_str();
  c->add_option("--side-rake-deg", a->side_rake_deg, "side rake")->capture_default_str();
  c->add_option("--velocity-m-s", a->velocity_m_s, "cutting velocity")->capture_default_str();
  c->add_option("--confinement-mpa", a->confinement_mpa, "mud pressure")->capture_default_str();
  c->add_option("--cut-length-mm", a->cut_length_mm, "cut length (default: the profile's)");
  c->add_option("--block-width-mm", a->block_width_mm, "3D block width (default 2.5 x groove)");
  c->add_option("--fidelity", a->fidelity, "thesis | standard | quick | test")->capture_default_str();
  c->add_option("--seed", a->seed, "specimen seed")->capture_default_str();
  c->add_option("--threads", a->threads, "threads (default: all cores)");
  c->add_option("--out", a->out, "folder for signals, plots, snapshots");
  c->add_flag("--snapshots", a->snapshots, "write VTK snapshots (ParaView) at the end of each pass");
  c->add_flag("--no-files", a->no_files, "write no signal or plot files");
  c->add_flag("--quiet", a->quiet, "no progress output");
  c->add_option("--format", a->format, "table | json | csv")->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace rockcut::cli
