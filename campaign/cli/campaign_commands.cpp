// plan, run, status and query: campaigns from study files into a database.
#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "campaign/cli/commands.h"
#include "campaign/interrupt.h"
#include "campaign/output.h"
#include "campaign/query.h"
#include "campaign/runner.h"
#include "campaign/slurm.h"
#include "campaign/study.h"
#include "core/cutting/cutting.h"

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

Study load(const std::string& file, const std::vector<std::string>& set) {
  try {
    return load_study(file, "", set);
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
}

struct PlanArgs {
  std::string study;
  std::vector<std::string> set;
  std::string format = "table";
};

void plan(const PlanArgs& a) {
  const OutputFormat f = parse_format(a.format);
  const Study s = load(a.study, a.set);
  nlohmann::ordered_json jobs = nlohmann::ordered_json::array();
  double total_cost = 0.0, total_s = 0.0;
  for (std::size_t i = 0; i < s.jobs.size(); ++i) {
    const JobSpec& j = s.jobs[i];
    nlohmann::ordered_json row;
    row["position"] = i;
    row["job_id"] = j.id;
    row["label"] = j.label();
    const double cost = j.estimate.particle_steps, secs = j.estimate.seconds;
    if (j.cut) {  // with what the estimate is made of
      row["est_particles"] = j.estimate.particles;
      row["est_steps"] = j.estimate.steps;
    }
    row["est_particle_steps"] = cost;
    row["est_core_s"] = secs;
    total_cost += cost;
    total_s += secs;
    if (f == OutputFormat::Json) row["params"] = j.params;
    jobs.push_back(row);
  }
  if (f == OutputFormat::Json) {
    nlohmann::ordered_json out;
    out["study"] = s.name;
    out["kind"] = s.kind;
    out["file"] = s.file;
    out["factors"] = s.factor_names;
    out["count"] = s.jobs.size();
    out["est_particle_steps"] = total_cost;
    out["est_core_s"] = total_s;
    out["jobs"] = jobs;
    print_records(out, f);
    return;
  }
  print_records(jobs, f);
  if (f == OutputFormat::Table)
    fmt::print(
        "\n{}: {} jobs, about {:.3g} particle-steps, ~{:.0f} core-seconds ({:.1f} min on 2 "
        "cores)\n",
        s.name, s.jobs.size(), total_cost, total_s, total_s / 120.0);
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
  const Study s = load(a.study, a.set);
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
    r = run_study(s, db, o);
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

struct StatusArgs {
  std::string db;
  std::string format = "table";
};

void status(const StatusArgs& a) {
  const OutputFormat f = parse_format(a.format);
  nlohmann::ordered_json st;
  try {
    st = database_status(a.db);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (f == OutputFormat::Json) {
    print_records(st, f);
    return;
  }
  nlohmann::ordered_json counts = nlohmann::ordered_json::array(),
                         problems = nlohmann::ordered_json::array();
  for (const auto& s : st) {
    counts.push_back({{"study", s["study"]},
                      {"total", s["total"]},
                      {"done", s["done"]},
                      {"running", s["running"]},
                      {"interrupted", s["interrupted"]},
                      {"pending", s["pending"]},
                      {"failed", s["failed"]}});
    for (const auto& p : status_problems(s)) {
      nlohmann::ordered_json row = {{"study", s["study"]}};
      row.update(p);
      problems.push_back(row);
    }
  }
  print_records(counts, f);
  if (!problems.empty()) {
    fmt::print("\n");
    print_records(problems, f);
  }
}

struct QueryArgs {
  std::string db;
  QueryOptions q;
  std::string columns;
  std::string format = "table";
};

void query(QueryArgs a) {
  const OutputFormat f = parse_format(a.format);
  std::stringstream ss(a.columns);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) a.q.columns.push_back(c);
  nlohmann::ordered_json rows;
  try {
    rows = query_database(a.db, a.q);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  print_records(rows, f);
}

}  // namespace

void add_campaign_commands(CLI::App& app) {
  auto p = std::make_shared<PlanArgs>();
  CLI::App* plan_cmd =
      app.add_subcommand("plan", "expand a study into its jobs, with their estimated cost");
  plan_cmd->add_option("study", p->study, "study file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--set", p->set, "KEY=VALUE: override a default of the study (repeatable)");
  plan_cmd->add_option("--format", p->format, "table | json | csv")->capture_default_str();
  plan_cmd->callback([p] { plan(*p); });

  auto r = std::make_shared<RunArgs>();
  CLI::App* run_cmd = app.add_subcommand(
      "run", "run a study's jobs into a database (resumes; skips finished jobs)");
  run_cmd->add_option("study", r->study, "study file (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--set", r->set, "KEY=VALUE: override a default of the study (repeatable)");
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

  auto s = std::make_shared<StatusArgs>();
  CLI::App* status_cmd =
      app.add_subcommand("status", "what is done, running, pending and failed (and why)");
  status_cmd->add_option("db", s->db, "database")->required();
  status_cmd->add_option("--format", s->format, "table | json | csv")->capture_default_str();
  status_cmd->callback([s] { status(*s); });

  auto q = std::make_shared<QueryArgs>();
  CLI::App* query_cmd =
      app.add_subcommand("query", "result rows: job parameters and results together");
  query_cmd->add_option("db", q->db, "database")->required();
  query_cmd->add_option("--where", q->q.where,
                        "COLUMN OP VALUE (= != < <= > >= ~), repeatable, ANDed");
  query_cmd->add_option("--columns", q->columns, "comma-separated columns (default: all)");
  query_cmd->add_option("--kind", q->q.kind, "cut | lab | jobs | auto")->capture_default_str();
  query_cmd->add_option("--study", q->q.study, "only this study's jobs");
  query_cmd->add_option("--order-by", q->q.order_by, "a column (default: design order)");
  query_cmd->add_option("--sql", q->q.sql,
                        "any read-only SQL (views: v_cut_results, v_lab_results, v_jobs)");
  query_cmd->add_option("--format", q->format, "table | json | csv")->capture_default_str();
  query_cmd->callback([q] { query(*q); });
}

}  // namespace rockcut::cli
