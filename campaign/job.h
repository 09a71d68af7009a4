// One campaign job: its fully resolved parameters (canonical JSON, the same keys as
// the `rockcut cut` / `rockcut lab` flags with '_'), its identity, and running it.
// This layer turns parameters into core jobs; it knows nothing of contact laws.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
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

// The parameters a resolved cut job is stored and grouped by (the database's job
// columns, the summaries' groups), in display order; and those only a lab job has.
const std::vector<std::string>& cut_parameter_keys();
const std::vector<std::string>& lab_parameter_keys();

// Hash (16 hex digits) of the canonical parameters and the physics version.
std::string job_id(const Params& resolved);

// Estimated cost: particle-steps (longest-first scheduling, `rockcut plan`) and wall
// seconds on one thread of this class of machine.
struct JobEstimate {
  double particle_steps = 0.0, seconds = 0.0;
  double seconds_earliest = 0.0;  // with a cut's early stop on, the least it may take
  std::size_t particles = 0;      // a cut's block and steps, what the estimate is made of
  std::int64_t steps = 0;
  // One core's seconds to build the job's specimen, where it is not cached yet (jobs with
  // the same specimen key share it; specimens_to_build counts each once).
  double specimen_seconds = 0.0;
};

// What a lab job runs: the card and the test.
struct LabJob {
  Material material;
  LabOptions options;
};

// A job resolved once, into everything that planning, scheduling, storing and the Slurm
// shards read: its parameters, its identity, the core job it runs (on the card as it was
// read then), the key of the specimen it needs and its cost.
struct ResolvedJob {
  Params params;              // fully resolved, canonical
  std::string id;             // job_id(params)
  std::optional<CutJob> cut;  // a cut job's core job
  std::optional<LabJob> lab;  // a lab job's
  std::string specimen_key;   // jobs with equal keys share one specimen
  JobEstimate estimate;
};

// resolve_cut_params or resolve_lab_params by kind, then everything else the job's value
// holds. Throws like them.
ResolvedJob resolve_job(const std::string& kind, const Params& given,
                        const std::string& materials_dir = "");

// Builds (or finds in the cache) the job's specimen.
void prepare_job_specimen(const ResolvedJob& job, int threads, const std::string& cache_dir);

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
  std::function<void(double fraction)> on_progress;
};

// Runs one job and never throws but Interrupted (campaign/interrupt.h, from on_progress):
// a failure is an outcome with its reason.
JobOutcome execute_job(const ResolvedJob& job, const JobContext& ctx);

std::string file_checksum(const std::string& path);

}  // namespace rockcut
