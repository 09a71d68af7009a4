// rockcut prepare STUDY: the specimens a study needs, built into the shared cache before
// its jobs start.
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

struct PrepareArgs {
  std::string study;
  std::vector<std::string> set;
  int threads = 0;
  std::string cache_dir;
  std::string format = "table";
};

void prepare(const PrepareArgs& a) {
  const OutputFormat f = parse_format(a.format);
  const Study s = load_study_file(a.study, a.set);
  const int threads = a.threads > 0
                          ? a.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::string cache = a.cache_dir.empty() ? default_specimen_cache_dir() : a.cache_dir;
  // Distinct specimens in design order, with the jobs that share each.
  std::vector<std::string> keys;
  std::map<std::string, std::pair<std::size_t, int>> first_and_count;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  int failed = 0;
  for (std::size_t i = 0; i < s.jobs.size(); ++i) {
    const std::string& key = s.jobs[i].specimen_key;
    auto [it, fresh] = first_and_count.try_emplace(key, i, 0);
    ++it->second.second;
    if (fresh) keys.push_back(key);
  }
  for (const auto& key : keys) {
    const auto [first, count] = first_and_count.at(key);
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::ordered_json row;
    row["specimen_key"] = key;
    row["jobs"] = count;
    try {
      prepare_job_specimen(s.jobs[first], threads, cache);
      row["status"] = "ready";
      row["error"] = "";
    } catch (const std::exception& e) {
      row["status"] = "failed";
      row["error"] = e.what();
      ++failed;
    }
    row["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(row);
  }
  print_records(rows, f);
  if (failed > 0) {
    std::fflush(stdout);
    std::exit(4);
  }
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto p = std::make_shared<PrepareArgs>();
  CLI::App* prepare_cmd = app.add_subcommand(
      "prepare", "build the specimens a study's jobs need into the specimen cache");
  prepare_cmd->add_option("study", p->study, "study file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  prepare_cmd->add_option("--set", p->set, kSetOptionHelp);
  prepare_cmd->add_option("--threads", p->threads, "threads per specimen (default: all cores)");
  prepare_cmd->add_option("--cache-dir", p->cache_dir,
                          "specimen cache (default $ROCKCUT_CACHE_DIR or results/specimens)");
  prepare_cmd->add_option("--format", p->format, "table | json | csv")->capture_default_str();
  prepare_cmd->callback([p] { prepare(*p); });
}

}  // namespace rockcut::cli
