// rockcut run: a study's jobs into its database; resumes, and skips what is done.
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "campaign/cli/commands.h"
#include "campaign/interrupt.h"
#include "campaign/output.h"
#include "campaign/replicates.h"
#include "campaign/runner.h"
#include "campaign/slurm.h"
#include "campaign/study.h"

namespace rockcut::cli {

namespace {

// How this process was started, shell-quoted: the command that resumes an interrupted run.
std::string this_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string line;
  for (std::string arg; std::getline(in, arg, '\0');)
    line += (line.empty() ? "" : " ") + shell_quote(arg);
  return line;
}

struct RunArgs {
  std::string study;
  std::vector<std::string> set;
  std::string db;
  int jobs = 0, threads_per_job = 0;
  bool retry_failed = false, force = false, quiet = false, no_files = false, snapshots = false;
  std::string shard;
  std::string format = "table";
};

void run(const RunArgs& a) {
  const OutputFormat f = parse_format(a.format);
  const Study s = load_study_file(a.study, a.set);
  RunOptions o;
  o.jobs = a.jobs;
  o.threads_per_job = a.threads_per_job;
  o.retry_failed = a.retry_failed;
  o.force = a.force;
  o.quiet = a.quiet;
  o.write_files = !a.no_files;
  o.snapshots = a.snapshots;
  if (a.snapshots && a.no_files) throw UsageError("--snapshots needs files: drop --no-files");
  if (!a.shard.empty()) {
    char slash = 0;
    std::istringstream in(a.shard);
    if (!(in >> o.shard_index >> slash >> o.shard_count) || slash != '/' || !in.eof())
      throw UsageError("--shard takes I/N, e.g. 0/4");
  }
  o.resume_command = this_command_line();
  const std::string db = a.db.empty() ? default_database(s) : a.db;
  RunSummary r;
  try {
    r = run_adaptive_study(s, db, o);  // run_study itself for a fixed replicate count
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  nlohmann::ordered_json j;
  j["study"] = s.name;
  j["database"] = db;
  j["planned"] = r.planned;
  j["already_done"] = r.already_done;
  j["skipped_failed"] = r.skipped_failed;
  j["ran"] = r.ran;
  j["succeeded"] = r.succeeded;
  j["failed"] = r.failed;
  j["failed_total"] = r.failed_total;
  j["jobs_side_by_side"] = r.jobs;
  j["threads_per_job"] = r.threads_per_job;
  j["wall_s"] = r.wall_s;
  if (s.replicates.adaptive()) {
    j["replicate_rounds"] = r.rounds;
    j["points_at_max_replicates"] = r.points_at_max;
  }
  if (r.stopped_by != 0) {
    j["stopped_by"] = signal_name(r.stopped_by);
    j["interrupted"] = r.interrupted;
  }
  print_records(j, f);
  // A stop signal: 128 + its number, as if it had killed us (143 SIGTERM, 130 SIGINT).
  if (r.stopped_by != 0) std::exit(128 + r.stopped_by);
  // Exit status 4: some job of the study is failed (see `rockcut status`).
  if (r.failed_total > 0) std::exit(4);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto r = std::make_shared<RunArgs>();
  CLI::App* run_cmd = app.add_subcommand(
      "run", "run a study's jobs into a database (resumes; skips finished jobs)");
  run_cmd->add_option("study", r->study, "study file (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--set", r->set, kSetOptionHelp);
  run_cmd->add_option("--db", r->db, "database (default results/<study>.db)");
  run_cmd->add_option("--jobs", r->jobs, "jobs side by side (default: min(cores, jobs))");
  run_cmd->add_option("--threads-per-job", r->threads_per_job,
                      "threads in each job (default: cores / jobs)");
  run_cmd->add_flag("--retry-failed", r->retry_failed, "run failed jobs again");
  run_cmd->add_flag("--force", r->force, "run every job again, finished ones too");
  run_cmd->add_option("--shard", r->shard,
                      "run only shard I of N (I/N): jobs whose position % N == I");
  run_cmd->add_flag("--no-files", r->no_files, "write no signal or plot files");
  run_cmd->add_flag("--snapshots", r->snapshots,
                    "also write VTK snapshots (ParaView) at the end of each pass");
  run_cmd->add_flag("--quiet", r->quiet, "no progress output");
  run_cmd->add_option("--format", r->format, "table | json | csv")->capture_default_str();
  run_cmd->callback([r] { run(*r); });
}

}  // namespace rockcut::cli
