#include <fmt/format.h>
#include <spdlog/cfg/env.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>

#include "campaign/cli/commands.h"
#include "core/base/version.h"
#include "core/engine/simulation.h"
#include "core/rock/material.h"

int main(int argc, char** argv) {
  // Logs go to stderr: stdout carries the results (JSON for scripts).
  spdlog::set_default_logger(spdlog::stderr_color_mt("rockcut"));
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug for the engine's chatter
  CLI::App app{"rockcut: DEM simulation of PDC single-cutter rock cutting under confinement"};
  app.set_version_flag("--version", fmt::format("rockcut {} (commit {}; {})", rockcut::kVersion,
                                                rockcut::git_commit(), rockcut::kNumerics));
  app.require_subcommand(1);
  rockcut::cli::add_lab_commands(app);
  rockcut::cli::add_bench_command(app);
  rockcut::cli::add_calibrate_command(app);
  rockcut::cli::add_specimen_command(app);
  rockcut::cli::add_cut_command(app);
  rockcut::cli::add_plan_command(app);
  rockcut::cli::add_run_command(app);
  rockcut::cli::add_status_command(app);
  rockcut::cli::add_query_command(app);
  rockcut::cli::add_summary_command(app);
  rockcut::cli::add_report_command(app);
  rockcut::cli::add_merge_command(app);
  rockcut::cli::add_submit_command(app);
  rockcut::cli::add_prepare_command(app);
  rockcut::cli::add_regress_command(app);
  rockcut::cli::add_fingerprint_command(app);
  rockcut::cli::add_compare_command(app);
  rockcut::cli::add_replay_stop_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const rockcut::MaterialError& e) {
    fmt::print(stderr, "rockcut: error: {}\n", e.what());
    return 2;
  } catch (const rockcut::cli::UsageError& e) {
    fmt::print(stderr, "rockcut: error: {}\n", e.what());
    return 2;
  } catch (const rockcut::SimulationError& e) {
    fmt::print(stderr, "rockcut: simulation failed: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rockcut: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
