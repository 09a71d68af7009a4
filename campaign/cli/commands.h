// The rockcut subcommands; each file registers its own.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace rockcut::cli {

void add_lab_commands(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_specimen_command(CLI::App& app);
void add_cut_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_status_command(CLI::App& app);
void add_query_command(CLI::App& app);
void add_summary_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_submit_command(CLI::App& app);
void add_prepare_command(CLI::App& app);
void add_regress_command(CLI::App& app);
void add_fingerprint_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_replay_stop_command(CLI::App& app);

// The help of every command's --set (run, plan, prepare, submit): one meaning everywhere.
inline constexpr const char* kSetOptionHelp =
    "KEY=VALUE: override a default of the study, give a factor the levels named, or set the "
    "replicates (repeatable)";

// Bad input (a file, a key, a value): exit status 2, nothing run.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rockcut::cli

namespace rockcut {
struct Study;
namespace cli {
// A study file with --set overrides; a bad file is a UsageError naming file, line and key.
Study load_study_file(const std::string& file, const std::vector<std::string>& set);
}  // namespace cli
}  // namespace rockcut
