#include <filesystem>
#include <memory>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "campaign/progress.h"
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

nlohmann::ordered_json pass_json(const PassResult& p, int dim) {
  nlohmann::ordered_json j;
  j["pass"] = p.pass;
  j["doc_mm"] = p.doc * 1e3;
  j["offset_mm"] = p.y_offset * 1e3;
  // 2D: the area of the 1 m thick slice the forces act on (doc x 1000 mm).
  j["ac_mm2"] = p.ac * 1e6;
  j["ac_nominal_mm2"] = p.ac_nominal * 1e6;
  j["ac_convention"] = "ac_mm2: exact projection of the cutter below the rock left by earlier passes; "
                       "e_mpa, s_mpa on it; e_nominal_mpa on the sharp cutter's closed form (the study's convention)";
  nlohmann::ordered_json faces;
  for (const auto& [n, v] : p.ac_per_face) faces[n] = v * 1e6;
  j["ac_per_face_mm2"] = faces;
  if (p.ac_bookkeeping.face + p.ac_bookkeeping.chamfer > 0.0) {
    j["ac_bookkeeping_face_mm2"] = p.ac_bookkeeping.face * 1e6;
    j["ac_bookkeeping_chamfer_mm2"] = p.ac_bookkeeping.chamfer * 1e6;
  }
  j["mean_doc_mm"] = p.mean_doc * 1e3;
  j["e_mpa"] = p.metrics.e * 1e-6;
  j["s_mpa"] = p.metrics.s * 1e-6;
  j["m"] = p.metrics.m;
  j["e_nominal_mpa"] = p.e_nominal * 1e-6;
  j["s_nominal_mpa"] = p.s_nominal * 1e-6;
  j["ft_mean_n"] = p.metrics.ft_mean;
  j["ft_std_n"] = p.metrics.ft_std;
  j["ft_max_n"] = p.metrics.ft_max;
  j["fn_mean_n"] = p.metrics.fn_mean;
  j["fn_std_n"] = p.metrics.fn_std;
  j["fn_max_n"] = p.metrics.fn_max;
  j["fl_mean_n"] = p.metrics.fl_mean;
  j["fl_std_n"] = p.metrics.fl_std;
  if (dim == 2) {
    j["ft_mean_n_per_cm"] = p.metrics.ft_mean / 100.0;
    j["fn_mean_n_per_cm"] = p.metrics.fn_mean / 100.0;
  }
  j["cracks_tension"] = p.cracks_tension;
  j["cracks_shear"] = p.cracks_shear;
  j["cracks_penetration"] = p.cracks_penetration;
  j["cracks_per_mm"] = p.cracks_per_mm;
  j["steady_window_mm"] = {p.window.x_begin * 1e3, p.window.x_end * 1e3};
  j["steady_window_found"] = p.window.found;
  j["steady_window_method"] = p.window.method;
  if (!p.window.note.empty()) j["steady_window_note"] = p.window.note;
  j["steps"] = p.steps;
  j["wall_s"] = p.wall_s;
  return j;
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
  nlohmann::ordered_json j;
  j["dim"] = r.dim;
  j["material"] = job.material.name;
  j["cutter"] = job.cutter.shape;
  j["edge"] = job.cutter.edge;
  j["back_rake_deg"] = job.cutter.back_rake_deg;
  j["side_rake_deg"] = job.cutter.side_rake_deg;
  j["velocity_m_s"] = job.velocity;
  j["confinement_mpa"] = job.confinement * 1e-6;
  j["fidelity"] = r.fidelity;
  j["cutter_normal_stiffness_n_per_m"] = job.material.cutter_normal_stiffness;
  j["cutter_friction"] = job.material.cutter_friction;
  // The first pass's results at the top level; every pass under "passes".
  const nlohmann::ordered_json first = pass_json(r.passes.front(), r.dim);
  for (const auto& [k, v] : first.items()) j[k] = v;
  j["particles"] = r.particles;
  j["bonds"] = r.bonds;
  j["block_mm"] = {r.block_length * 1e3, r.block_width * 1e3, r.block_height * 1e3};
  j["cut_length_mm"] = r.cut_length * 1e3;
  j["dt_s"] = r.dt;
  j["steps"] = r.steps;
  j["confinement_steps"] = r.confinement_steps;
  j["cracks_confinement"] = r.cracks_confinement;
  j["balls_escaped"] = r.balls_escaped;
  j["threads"] = r.threads;
  j["wall_s"] = r.wall_s;
  j["specimen_key"] = r.specimen_key;
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  for (const PassResult& p : r.passes) passes.push_back(pass_json(p, r.dim));
  j["passes"] = passes;
  if (!a.no_files) {
    std::filesystem::create_directories(dir);
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    for (const PassResult& p : r.passes) {
      Table t = p.signals;
      t.attributes["material"] = job.material.name;
      t.attributes["confinement_mpa"] = fmt::format("{}", job.confinement * 1e-6);
      t.attributes["doc_mm"] = fmt::format("{}", p.doc * 1e3);
      t.attributes["steady_window_mm"] = fmt::format("{} {}", p.window.x_begin * 1e3, p.window.x_end * 1e3);
      const std::string base = fmt::format("{}/pass{}", dir, p.pass);
      write_hdf5(t, base + "_signals.h5");
      write_csv(t, base + "_signals.csv");
      PlotSpec plot;
      plot.title = fmt::format("pass {}: DOC {:g} mm, p {:g} MPa, E {:.0f} MPa", p.pass, p.doc * 1e3,
                               job.confinement * 1e-6, p.metrics.e * 1e-6);
      plot.x_label = "cutter position (mm)";
      plot.y_label = r.dim == 2 ? "force per m of thickness (N)" : "force (N)";
      plot.series = {{"x", r.dim == 2 ? "ft_smoothed" : "ft", "Ft (tangential)"},
                     {"x", r.dim == 2 ? "fn_smoothed" : "fn", "Fn (normal)"}};
      plot.y2_label = "cracks";
      plot.series_y2 = {{"x", "cracks_tension", "tension cracks"}, {"x", "cracks_shear", "shear cracks"}};
      nlohmann::ordered_json pf;
      pf["signals"] = base + "_signals.h5";
      pf["signals_csv"] = base + "_signals.csv";
      if (write_plot(t, plot, base + "_forces.png")) pf["plot"] = base + "_forces.png";
      files.push_back(pf);
    }
    if (a.snapshots) j["snapshots"] = job.snapshot_dir;
    j["files"] = files;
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
