// rockcut merge SHARDS... --into DB: shard databases merged into the campaign database
// (campaign/merge.h).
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

struct MergeArgs {
  std::vector<std::string> shards;
  std::string into;
  std::string slurm_dir, slurm_array, slurm_tasks;
  std::string format = "table";
};

// shard-<I>.db in a campaign folder, by I.
std::vector<std::string> shards_in(const std::string& dir) {
  static const std::regex re(R"(shard-(\d+)\.db)");
  std::vector<std::pair<long, std::string>> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(name, m, re))
      found.emplace_back(std::stol(m[1].str()), e.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (const auto& [i, p] : found) out.push_back(p);
  return out;
}

void merge(const MergeArgs& a) {
  const OutputFormat f = parse_format(a.format);
  if (!a.slurm_array.empty() && a.slurm_dir.empty())
    throw UsageError("--slurm-array needs --slurm-dir");
  std::vector<std::string> shards = a.shards;
  if (shards.empty()) {
    if (a.slurm_dir.empty()) throw UsageError("merge: name the shard databases (or a --slurm-dir)");
    if (!fs::is_directory(a.slurm_dir)) throw UsageError(a.slurm_dir + ": no such folder");
    shards = shards_in(a.slurm_dir);
  }
  MergeSummary m;
  try {
    m = merge_databases(shards, a.into);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  nlohmann::ordered_json j;
  j["database"] = a.into;
  j["shards"] = m.shards;
  j["campaigns_added"] = m.campaigns_added;
  j["campaigns_updated"] = m.campaigns_updated;
  j["jobs_added"] = m.jobs_added;
  j["jobs_replaced"] = m.jobs_replaced;
  j["jobs_kept"] = m.jobs_kept;
  j["results_copied"] = m.results_copied;
  j["links_changed"] = m.links_changed;
  j["changed"] = m.changed();
  nlohmann::ordered_json tasks;
  if (!a.slurm_array.empty()) {
    std::vector<int> ids;
    try {
      ids = parse_task_ranges(a.slurm_tasks);
    } catch (const std::exception&) {
      throw UsageError("--slurm-tasks takes task ids such as 0-3,7, not '" + a.slurm_tasks + "'");
    }
    tasks = record_array_tasks(fs::absolute(a.slurm_dir).string(), a.into, a.slurm_array, ids);
    std::map<std::string, int> outcomes;
    for (const auto& t : tasks["tasks"]) ++outcomes[t["outcome"].get<std::string>()];
    std::string s;
    for (const auto& [k, n] : outcomes) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", n, k);
    j["array_job"] = a.slurm_array;
    j["array_tasks"] = s;
    j["jobs_marked_failed"] = tasks["jobs_marked_failed"];
  }
  // Counts after the merge (and after marking the jobs of dead tasks).
  std::map<std::string, long long> counts;
  constexpr const char* kStates[] = {"done", "running", "interrupted", "pending", "failed"};
  for (const auto& s : database_status(a.into))
    for (const char* k : kStates) counts[k] += s[k].get<long long>();
  for (const char* k : kStates) j[k] = counts[k];
  if (f == OutputFormat::Json && !tasks.is_null()) j["tasks"] = tasks["tasks"];
  print_records(j, f);
  if (f != OutputFormat::Json && !tasks.is_null() && !tasks["tasks"].empty()) {
    fmt::print("\n");
    print_records(tasks["tasks"], f);
  }
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge_cmd = app.add_subcommand("merge",
                                           "merge shard databases into a campaign database "
                                           "(idempotent; finished jobs are never replaced)");
  merge_cmd->add_option("shards", m->shards,
                        "shard databases (default: the shard-*.db of --slurm-dir)");
  merge_cmd->add_option("--into", m->into, "the campaign database (created if missing)")
      ->required();
  merge_cmd->add_option("--slurm-dir", m->slurm_dir, "campaign folder of `rockcut submit --slurm`");
  merge_cmd->add_option(
      "--slurm-array", m->slurm_array,
      "array job id: record how its tasks ended; the jobs of dead tasks become failed");
  merge_cmd->add_option("--slurm-tasks", m->slurm_tasks,
                        "the array's task ids, e.g. 0-23 (default: from submission.json)");
  merge_cmd->add_option("--format", m->format, "table | json | csv")->capture_default_str();
  merge_cmd->callback([m] { merge(*m); });
}

}  // namespace rockcut::cli
