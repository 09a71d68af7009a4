// rockcut submit STUDY --slurm: a study on a Slurm cluster (campaign/slurm.h), as an
// array of shards, with the specimens built first and a merge job last.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "campaign/cli/commands.h"
#include "campaign/merge.h"
#include "campaign/output.h"
#include "campaign/query.h"
#include "campaign/runner.h"
#include "campaign/slurm.h"
#include "campaign/study.h"
#include "core/rock/specimen_generation.h"

namespace rockcut::cli {

namespace {

namespace fs = std::filesystem;

struct SubmitArgs {
  std::string study;
  bool slurm = false;
  std::vector<std::string> set;
  std::string db;
  std::string partition, time, cache_dir;
  std::vector<std::string> sbatch_args;
  int cpus_per_task = 1, shards = 0, jobs_per_task = 0, array_max = 0;
  bool no_prepare = false, no_files = false, retry_failed = false, dry_run = false, wait = false;
  double wait_timeout = 0.0;
  std::string format = "table";
};

// The study's row of `rockcut status`, and its failed and running jobs.
nlohmann::ordered_json study_status(const std::string& db, const std::string& study) {
  for (const auto& s : database_status(db))
    if (s["study"] == study) return s;
  return nlohmann::ordered_json::object();
}

void print_status(const nlohmann::ordered_json& s, OutputFormat f) {
  if (s.empty()) return;
  print_records({{"study", s["study"]},
                 {"total", s["total"]},
                 {"done", s["done"]},
                 {"running", s["running"]},
                 {"interrupted", s["interrupted"]},
                 {"pending", s["pending"]},
                 {"failed", s["failed"]}},
                f);
  const nlohmann::ordered_json problems = status_problems(s);
  if (!problems.empty()) {
    fmt::print("\n");
    print_records(problems, f);
  }
}

void submit(const SubmitArgs& a) {
  const OutputFormat f = parse_format(a.format);
  if (!a.slurm) throw UsageError("submit: name the scheduler: --slurm (the only one so far)");
  if (a.shards > 0 && a.jobs_per_task > 0)
    throw UsageError("--shards and --jobs-per-task: give one of them");
  const Study s = load_study_file(a.study, a.set);
  if (s.replicates.adaptive())
    throw UsageError(fmt::format(
        "{}: replicates chosen from the scatter (replicates: {{min, max, precision_pct}}) run "
        "round by round with rockcut run; an array needs a fixed count: replicates: N",
        s.file));
  SlurmOptions o;
  o.db = a.db.empty() ? default_database(s) : a.db;
  std::error_code ec;
  o.exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec || o.exe.empty())
    throw std::runtime_error("cannot tell where this rockcut executable is (/proc/self/exe)");
  o.cache_dir =
      fs::absolute(a.cache_dir.empty() ? default_specimen_cache_dir() : a.cache_dir).string();
  o.set = a.set;
  o.partition = a.partition;
  o.time = a.time;
  o.sbatch_args = a.sbatch_args;
  o.cpus_per_task = a.cpus_per_task;
  o.shards = a.shards;
  o.jobs_per_task = a.jobs_per_task;
  o.array_max = a.array_max;
  o.prepare = !a.no_prepare;
  o.retry_failed = a.retry_failed;
  o.write_files = !a.no_files;
  o.dry_run = a.dry_run;
  SlurmSubmission sub;
  try {
    sub = submit_study(s, a.study, o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  nlohmann::ordered_json j = sub.to_json();
  if (sub.tasks.empty())
    spdlog::info("{}: nothing to submit: every job is finished{}", s.name,
                 a.retry_failed ? "" : " or failed (--retry-failed runs failed jobs again)");
  else if (a.dry_run)
    spdlog::info("dry run: scripts written to {}/scripts, nothing submitted", sub.folder);
  else
    spdlog::info("{}: submitted array job {} (tasks {} of {} shard(s)), merge job {}{}", s.name,
                 sub.array_job, format_task_ranges(sub.tasks), sub.shards, sub.merge_job,
                 sub.prepare_job.empty() ? "" : ", specimen job " + sub.prepare_job);
  const bool wait = a.wait && !a.dry_run && !sub.tasks.empty();
  if (!wait || f != OutputFormat::Json) {
    nlohmann::ordered_json shown = j;
    if (!a.dry_run && f != OutputFormat::Json) shown.erase("commands");
    if (f != OutputFormat::Json && a.dry_run) {
      shown.erase("commands");
      print_records(shown, f);
      fmt::print("\n");
      for (const auto& c : j["commands"]) fmt::print("{}\n", c.get<std::string>());
    } else {
      print_records(shown, f);
    }
    std::fflush(stdout);
  }
  if (!a.wait || a.dry_run) return;
  int code = 0;
  nlohmann::ordered_json out;
  out["submission"] = j;
  if (wait) {
    const SlurmWait w = wait_for_slurm_job(sub.merge_job, sub.array_job, a.wait_timeout);
    out["merge_state"] = w.state;
    out["merge_exit_code"] = w.exit_code;
    out["waited_s"] = w.waited_s;
    if (!w.left_queue) {
      if (w.reason == "DependencyNeverSatisfied") {
        spdlog::error("merge job {} can never run (DependencyNeverSatisfied); see {}/logs",
                      sub.merge_job, sub.folder);
        code = 1;
      } else {
        spdlog::error(
            "gave up waiting after {:.0f} s: merge job {} is {}; the jobs go on (rockcut status "
            "{})",
            w.waited_s, sub.merge_job, w.state, sub.db);
        code = 5;
      }
    } else if (!w.state.empty() && w.state != "COMPLETED") {
      spdlog::error("merge job {} ended {} (exit code {}); see {}/logs/merge-{}.out", sub.merge_job,
                    w.state, w.exit_code, sub.folder, sub.merge_job);
      code = 1;
    }
    const std::string tasks_file = fmt::format("{}/tasks-{}.json", sub.folder, sub.array_job);
    if (fs::exists(tasks_file)) {
      std::ifstream in(tasks_file);
      const nlohmann::ordered_json t = nlohmann::ordered_json::parse(in);
      nlohmann::ordered_json bad = nlohmann::ordered_json::array();
      for (const auto& task : t["tasks"])
        if (task["outcome"] != "ok") bad.push_back(task);
      out["tasks_not_ok"] = bad;
      for (const auto& task : bad)
        spdlog::warn("array task {}_{} {} ({}, exit code {}): {}", sub.array_job,
                     task["task"].get<int>(), task["outcome"].get<std::string>(),
                     task["state"].get<std::string>(), task["exit_code"].get<std::string>(),
                     task["log"].get<std::string>());
    }
  }
  const nlohmann::ordered_json st =
      fs::exists(sub.db) ? study_status(sub.db, s.name) : nlohmann::ordered_json::object();
  out["status"] = st;
  if (f == OutputFormat::Json) {
    print_records(out, f);
  } else {
    fmt::print("\n");
    print_status(st, f);
  }
  if (code == 0 && !st.empty() && st["done"] != st["total"])
    code = 4;  // failed or never run: see the status
  if (code != 0) {
    std::fflush(stdout);
    std::exit(code);
  }
}

}  // namespace

void add_submit_command(CLI::App& app) {
  auto s = std::make_shared<SubmitArgs>();
  CLI::App* submit_cmd = app.add_subcommand(
      "submit",
      "run a study on a Slurm cluster: a specimen step, a job array of shards, a merge job");
  submit_cmd->add_option("study", s->study, "study file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  submit_cmd->add_flag("--slurm", s->slurm, "submit to Slurm (sbatch)");
  submit_cmd->add_option("--set", s->set, kSetOptionHelp);
  submit_cmd->add_option("--db", s->db,
                         "campaign database (default results/<study>.db); the campaign "
                         "folder <db dir>/<study>-slurm/ goes beside it");
  submit_cmd->add_option("--partition", s->partition, "sbatch --partition");
  submit_cmd->add_option("--time", s->time, "sbatch --time of each job, e.g. 2:00:00");
  submit_cmd->add_option("--cpus-per-task", s->cpus_per_task, "CPUs of each array task")
      ->capture_default_str();
  submit_cmd->add_option("--shards", s->shards,
                         "array tasks N (kept for the campaign's later submissions)");
  submit_cmd->add_option("--jobs-per-task", s->jobs_per_task,
                         "or: N = ceil(jobs / J) (default J = 1, at most 1000 tasks)");
  submit_cmd->add_option("--array-max", s->array_max, "tasks running at once (--array=...%M)");
  submit_cmd->add_option("--sbatch-arg", s->sbatch_args,
                         "more sbatch options for every job, e.g. --sbatch-arg=--account=rock");
  submit_cmd->add_option("--cache-dir", s->cache_dir,
                         "shared specimen cache (default $ROCKCUT_CACHE_DIR or results/specimens)");
  submit_cmd->add_flag("--no-prepare", s->no_prepare,
                       "no specimen step: each task builds the specimens it needs");
  submit_cmd->add_flag("--no-files", s->no_files, "the jobs write no signal or plot files");
  submit_cmd->add_flag("--retry-failed", s->retry_failed,
                       "run failed jobs again (finished ones are never repeated)");
  submit_cmd->add_flag("--dry-run", s->dry_run,
                       "write the scripts and print the sbatch commands; submit nothing");
  submit_cmd->add_flag("--wait", s->wait,
                       "wait for the merge job, then print the campaign's status");
  submit_cmd->add_option("--wait-timeout", s->wait_timeout,
                         "seconds --wait waits at most (0 = no limit)");
  submit_cmd->add_option("--format", s->format, "table | json | csv")->capture_default_str();
  submit_cmd->callback([s] { submit(*s); });
}

}  // namespace rockcut::cli
