// One campaign job: its fully resolved parameters (canonical JSON, the same keys as
// the `rockcut cut` / `rockcut lab` flags with '_'), its identity, and running it.
// This layer turns parameters into core jobs; it knows nothing of contact laws.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/cutting/cutting.h"
#include "core/lab/lab.h"

namespace rockcut {

using Params = nlohmann::ordered_json;

// Fills every default, normalises what does not apply (no chamfer on a sharp cutter),
// resolves groove overlaps into offsets and records the material card's fingerprint,
// in a fixed key order. Throws std::invalid_argument naming the parameter.
Params resolve_cut_params(const Params& given, const std::string& materials_dir = "");
Params resolve_lab_params(const Params& given, const std::string& materials_dir = "");
Params resolve_params(const std::string& kind, const Params& given,
                      const std::string& materials_dir = "");

// The parameters a resolved cut job is stored and grouped by (the database's job
// columns, the summaries' groups), in display order; and those only a lab job has.
const std::vector<std::string>& cut_parameter_keys();
const std::vector<std::string>& lab_parameter_keys();

// Hash (16 hex digits) of the canonical parameters and the physics version.
std::string job_id(const Params& resolved);

CutJob cut_job_from(const Params& resolved, const std::string& materials_dir = "");
LabOptions lab_options_from(const Params& resolved);

// The key of the specimen a job needs; jobs with equal keys share one specimen.
std::string job_specimen_key(const Params& resolved, const std::string& materials_dir = "");
// Builds (or finds in the cache) that specimen.
void prepare_job_specimen(const Params& resolved, int threads, const std::string& cache_dir,
                          const std::string& materials_dir = "");
// Estimated cost, particle-steps (for longest-first scheduling and `rockcut plan`).
double estimate_job_cost(const Params& resolved, const std::string& materials_dir = "");
// Estimated wall seconds on one thread of this class of machine.
double estimate_job_seconds(const Params& resolved, const std::string& materials_dir = "");
// Both at once (the card is read and the block planned once).
struct JobEstimate {
  double particle_steps = 0.0, seconds = 0.0;
};
JobEstimate estimate_job(const Params& resolved, const std::string& materials_dir = "");

struct JobFile {
  std::string kind;  // signals_h5, signals_csv, plot, curve_csv, curve_h5
  int pass = 0;
  std::string path;
  std::string checksum;  // fnv1a64 of the file's bytes
};

struct JobOutcome {
  bool ok = false;
  std::string error;              // why it failed
  std::string error_kind;         // simulation | input | exception
  std::vector<Params> pass_rows;  // cut: one per pass (pass_json)
  Params lab_row;                 // lab: lab_record
  Params run;                     // particles, bonds, dt_s, steps, threads, wall_s, specimen_key...
  std::vector<JobFile> files;
};

struct JobContext {
  int threads = 1;
  std::string out_dir;     // this job's files; empty = none
  bool snapshots = false;  // VTK snapshots of each pass under out_dir/snapshots
  std::string cache_dir;   // specimens; empty = default
  std::string materials_dir;
  std::function<void(double fraction)> on_progress;
};

// Runs one job and never throws but Interrupted (campaign/interrupt.h, from on_progress):
// a failure is an outcome with its reason.
JobOutcome execute_job(const Params& resolved, const JobContext& ctx);

std::string file_checksum(const std::string& path);

}  // namespace rockcut
