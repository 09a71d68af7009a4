// `rockcut cut`: one linear cutting test from flags or a job file. A job file holds the
// same parameters as a study's jobs (the flag names with '_'), resolved by the same code.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "campaign/cli/commands.h"
#include "campaign/job.h"
#include "campaign/output.h"
#include "campaign/progress.h"
#include "campaign/records.h"
#include "campaign/yaml_json.h"
#include "core/base/data_paths.h"
#include "core/cutting/cutting.h"

namespace rockcut::cli {

namespace {

struct CutArgs {
  std::string job_file;
  Params flags = Params::object();  // only the parameters given on the command line
  int threads = 0;
  std::vector<int> alternate_threads;
  int confinement_interval = 0;
  double debris_contact_gap = 0.0;
  std::string out;
  bool snapshots = false, no_files = false, quiet = false;
  std::string format = "table";
};

// Job file first, flags over it; every parameter is checked by resolve_cut_params.
Params job_params(const CutArgs& a, YamlDocument* doc) {
  Params p = Params::object();
  if (!a.job_file.empty()) {
    try {
      *doc = load_yaml_document(a.job_file);
    } catch (const InputError& e) {
      throw UsageError(e.what());
    }
    if (!doc->json.is_object())
      throw UsageError(a.job_file + ": a job file is a map of parameters");
    for (const auto& [k, v] : doc->json.items()) {
      if (k == "snapshots" || k == "out") continue;  // outputs, not parameters
      p[k] = v;
    }
  }
  for (const auto& [k, v] : a.flags.items()) p[k] = v;
  return p;
}

void run(const CutArgs& a) {
  const OutputFormat f = parse_format(a.format);
  YamlDocument doc;
  const Params given = job_params(a, &doc);
  ResolvedJob planned;
  try {
    planned = resolve_job("cut", given);
  } catch (const std::invalid_argument& e) {
    // "key: why" -> the job file's line for that key when it came from the file.
    const std::string what = e.what();
    const std::string key = what.substr(0, what.find_first_of(":.["));
    const bool from_file = doc.json.is_object() && !a.flags.contains(key) && doc.json.contains(key);
    throw UsageError(from_file ? doc.where("/" + pointer_token(key) + "#key") + ": " + what : what);
  }
  CutJob job = *planned.cut;
  const bool file = doc.json.is_object();
  const bool snapshots = a.snapshots || (file && doc.json.value("snapshots", false));
  std::string dir = !a.out.empty() ? a.out : (file ? doc.json.value("out", "") : "");
  if (dir.empty())
    dir = results_dir() + fmt::format("/cut/{}-{}-{}-doc{:g}-p{:g}-{}-seed{}", job.material.name,
                                      job.cutter.shape, job.cutter.edge, job.passes[0].doc * 1e3,
                                      job.confinement * 1e-6, job.fidelity, job.seed);
  job.threads = a.threads;
  job.alternate_threads = a.alternate_threads;
  job.confinement_interval = a.confinement_interval;
  job.debris_contact_gap = a.debris_contact_gap;
  if (snapshots) job.snapshot_dir = dir + "/snapshots";
  // One bar a pass, in mm of cutter travel.
  struct PassProgress {
    std::unique_ptr<Progress> bar;
    int pass = 0;
  };
  auto progress = std::make_shared<PassProgress>();
  if (!a.quiet) {
    job.on_progress = [progress](int pass, double done, double total) {
      if (pass != progress->pass) {
        if (progress->bar) progress->bar->finish();
        progress->bar =
            std::make_unique<Progress>(fmt::format("cut, pass {}", pass), total * 1e3, "mm");
        progress->pass = pass;
      }
      progress->bar->update(done * 1e3);
    };
  }
  const CutResult r = run_cut(job);
  if (progress->bar) progress->bar->finish();
  nlohmann::ordered_json j = cut_record(job, r);
  j["job_id"] = planned.id;
  if (!a.no_files) {
    j["files"] = write_cut_files(job, r, dir);
    if (snapshots) j["snapshots"] = job.snapshot_dir;
  }
  print_records(j, f);
}

// A flag that, when given, sets the job parameter of the same name (with '_').
template <class T>
void param_flag(CLI::App* c, const std::shared_ptr<CutArgs>& a, const std::string& name,
                const std::string& help) {
  std::string key = name;
  for (char& ch : key) ch = ch == '-' ? '_' : ch;
  c->add_option_function<T>(
      "--" + name, [a, key](const T& v) { a->flags[key] = v; }, help);
}

}  // namespace

void add_cut_command(CLI::App& app) {
  auto a = std::make_shared<CutArgs>();
  CLI::App* c = app.add_subcommand("cut", "one linear cutting test (flags or a job file)");
  c->add_option("job", a->job_file, "job file (YAML) with the same parameters as the flags")
      ->check(CLI::ExistingFile);
  param_flag<std::string>(c, a, "dim", "2d or 3d (default 3d)");
  param_flag<std::string>(c, a, "material", "material card (default vosges-<dim>)");
  param_flag<std::string>(c, a, "cutter", "circular | rectangular (3D); 2D uses polyline2d");
  param_flag<std::string>(c, a, "edge", "sharp | chamfered | blunt (default sharp)");
  param_flag<double>(c, a, "diameter-mm", "cutter diameter (2D: segment length), default 13");
  param_flag<double>(c, a, "chamfer-angle-deg", "chamfer angle (default 45)");
  param_flag<double>(c, a, "chamfer-length-mm", "chamfer length (default 0.5)");
  param_flag<double>(c, a, "wearflat-mm", "wear flat length (blunt)");
  param_flag<double>(c, a, "doc-mm", "depth of cut (default 1)");
  param_flag<double>(c, a, "back-rake-deg", "back rake (default 15)");
  param_flag<double>(c, a, "side-rake-deg", "side rake (default 0)");
  param_flag<double>(c, a, "velocity-m-s", "cutting velocity (default 1)");
  param_flag<double>(c, a, "confinement-mpa", "mud pressure (default 0)");
  param_flag<double>(c, a, "cut-length-mm", "cut length (default: the profile's)");
  param_flag<double>(c, a, "block-length-mm", "block length (default: the profile's)");
  param_flag<double>(c, a, "block-width-mm",
                     "3D block width (default 2.5 x groove; slab: the groove)");
  param_flag<std::string>(
      c, a, "setup",
      "block | slab (3D slab test: sample as wide as the groove, half-height side walls)");
  param_flag<std::string>(c, a, "fidelity", "thesis | standard | quick | test (default quick)");
  param_flag<std::uint64_t>(c, a, "seed", "specimen seed (default 1)");
  param_flag<std::string>(c, a, "cutter-mud",
                          "what of the mud's pressure on the cutter counts in its forces: none "
                          "(contact forces, default) | uncovered (every face the lamp sees "
                          "uncovered) | pile (the cutter's back behind the debris pile)");
  param_flag<double>(c, a, "precision-pct",
                     "stop each pass once the 95 % half-widths of E and M are below this % "
                     "(default 0: cut to the end of the block)");
  param_flag<double>(c, a, "min-steady-mm",
                     "steady travel a pass cuts before it may stop on precision (default 5)");
  c->add_option("--threads", a->threads, "threads (default: all cores)");
  c->add_option("--alternate-threads", a->alternate_threads,
                "a timing run: the cutting phase switches between these thread counts every "
                "1000 steps and times each (thread_timing in the record), e.g. 1,2")
      ->delimiter(',');
  c->add_option("--confinement-interval", a->confinement_interval,
                "steps between two evaluations of the confinement (default 200 in 3D, 20 in 2D; "
                "a numerical experiment, docs/cutting-experiments.md)");
  param_flag<std::string>(
      c, a, "confinement-loads",
      "what the mud pressure loads: permeable-pile (the body and the debris touching "
      "it, but the pile above the initial surface lets the mud through to the rock "
      "under it; default) | permeable-pile-centres (the same, the pile counted by the "
      "grains' centres) | touching (the pile too) | bonded (intact rock only) | "
      "below-surface (not the pile, which still shades the rock under it) | "
      "compacted (debris only where it touches 4 grains or more, 3 in 2D)");
  param_flag<double>(c, a, "pile-edge-mm",
                     "with --confinement-loads permeable-pile-centres: the height above the "
                     "initial surface where the pile the mud flows through begins; the debris "
                     "below it stays loaded (default 0)");
  c->add_option("--debris-contact-gap", a->debris_contact_gap,
                "with --confinement-loads compacted: neighbours within this fraction of the "
                "smallest grain radius count as touching (0..0.25; a numerical experiment)")
      ->check(CLI::Range(0.0, 0.25))
      ->capture_default_str();
  c->add_option("--out", a->out, "folder for signals, plots, snapshots");
  c->add_flag("--snapshots", a->snapshots,
              "write VTK snapshots (ParaView) at the end of each pass");
  c->add_flag("--no-files", a->no_files, "write no signal or plot files");
  c->add_flag("--quiet", a->quiet, "no progress output");
  c->add_option("--format", a->format, "table | json | csv")->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace rockcut::cli
