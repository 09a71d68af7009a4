// rockcut plan: a study's jobs and what each will cost, before anything runs.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "campaign/replicates.h"
#include "campaign/runner.h"
#include "campaign/study.h"

namespace rockcut::cli {

namespace {

struct PlanArgs {
  std::string study, db;
  std::vector<std::string> set;
  std::string format = "table";
};

void plan(const PlanArgs& a) {
  const OutputFormat f = parse_format(a.format);
  const Study s = load_study_file(a.study, a.set);
  nlohmann::ordered_json jobs = nlohmann::ordered_json::array();
  double total_cost = 0.0, total_s = 0.0, total_earliest = 0.0;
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
    // With the early stop on: the least the job may take, if it stops at its first look.
    if (j.estimate.seconds_earliest < secs)
      row["est_core_s_earliest"] = j.estimate.seconds_earliest;
    total_cost += cost;
    total_s += secs;
    total_earliest += j.estimate.seconds_earliest;
    if (f == OutputFormat::Json) row["params"] = j.params;
    jobs.push_back(row);
  }
  std::vector<std::size_t> all(s.jobs.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const SpecimenBuild build = specimens_to_build(s.jobs, all);
  // Replicates chosen from the scatter: the jobs above are the first round; the bound is
  // every point at its max.
  std::size_t count_at_max = 0;
  double core_s_at_max = 0.0;
  for (const auto& point : s.point_replicates)
    for (const JobSpec& j : point) ++count_at_max, core_s_at_max += j.estimate.seconds;
  // And where its database stands: the rounds decided so far and the next one.
  const std::string db = a.db.empty() ? default_database(s) : a.db;
  std::optional<ReplicateState> state;
  if (s.replicates.adaptive() && std::filesystem::exists(db))
    state = replicate_state(s, finished_values(db, s));
  std::size_t decided = 0, wanting = 0;
  if (state)
    for (std::size_t p = 0; p < state->counts.size(); ++p)
      decided += state->counts[p], wanting += state->next[p].next > state->counts[p];
  if (f == OutputFormat::Json) {
    nlohmann::ordered_json out;
    out["study"] = s.name;
    out["kind"] = s.kind;
    out["file"] = s.file;
    out["factors"] = s.factor_names;
    out["count"] = s.jobs.size();
    out["est_particle_steps"] = total_cost;
    out["est_core_s"] = total_s;
    if (total_earliest < total_s) out["est_core_s_earliest"] = total_earliest;
    // Not in est_core_s: a second run of the study finds them cached.
    out["specimens_to_build"] = build.count;
    out["est_core_s_specimens"] = build.seconds;
    if (s.replicates.adaptive()) {
      out["replicates"] = {{"min", s.replicates.min},
                           {"max", s.replicates.max},
                           {"precision_pct", s.replicates.precision_pct}};
      out["count_at_max"] = count_at_max;
      out["est_core_s_at_max"] = core_s_at_max;
      if (state) {
        out["database"] = db;
        out["rounds_done"] = state->rounds;
        out["jobs_decided"] = decided;
        out["points_asking_for_more"] = wanting;
        out["jobs_next_round"] = state->jobs_next;
        out["est_core_s_next_round"] = state->core_s_next;
      }
    }
    out["jobs"] = jobs;
    print_records(out, f);
    return;
  }
  print_records(jobs, f);
  if (f != OutputFormat::Table) return;
  fmt::print(
      "\n{}: {} jobs, about {:.3g} particle-steps, ~{:.0f} core-seconds ({:.1f} min on 2 "
      "cores)\n",
      s.name, s.jobs.size(), total_cost, total_s, total_s / 120.0);
  if (build.count > 0)
    fmt::print(
        "  and {} specimen(s) not cached yet, ~{:.0f} core-seconds to build them first "
        "({:.1f} min on 2 cores in all)\n",
        build.count, build.seconds, (total_s + build.seconds) / 120.0);
  if (s.replicates.adaptive())
    fmt::print(
        "  replicates chosen from the scatter: these are the first {} a point; rockcut run adds "
        "seeds where E or M is wider than +-{:g} % (95 %), up to {} a point: at most {} jobs, "
        "~{:.0f} core-seconds ({:.1f} min on 2 cores)\n",
        s.replicates.min, s.replicates.precision_pct, s.replicates.max, count_at_max, core_s_at_max,
        core_s_at_max / 120.0);
  if (state && state->rounds == 0)
    fmt::print("  {}: the first round is not finished yet\n", db);
  else if (state && state->jobs_next == 0)
    fmt::print("  {}: {} round(s), {} jobs: no point asks for more\n", db, state->rounds, decided);
  else if (state)
    fmt::print(
        "  {}: {} round(s), {} jobs so far; the next round adds {} jobs for {} point(s), ~{:.0f} "
        "core-seconds\n",
        db, state->rounds, decided, state->jobs_next, wanting, state->core_s_next);
  if (total_earliest < total_s)
    fmt::print(
        "  with the early stop on precision: as little as ~{:.0f} core-seconds if every pass "
        "stops at its first look; the figure above counts every pass to its block's end\n",
        total_earliest);
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto p = std::make_shared<PlanArgs>();
  CLI::App* plan_cmd =
      app.add_subcommand("plan", "expand a study into its jobs, with their estimated cost");
  plan_cmd->add_option("study", p->study, "study file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  plan_cmd->add_option("--db", p->db,
                       "replicates chosen from the scatter: the database whose results decide "
                       "the next round (default: the study's own)");
  plan_cmd->add_option("--set", p->set, kSetOptionHelp);
  plan_cmd->add_option("--format", p->format, "table | json | csv")->capture_default_str();
  plan_cmd->callback([p] { plan(*p); });
}

}  // namespace rockcut::cli
