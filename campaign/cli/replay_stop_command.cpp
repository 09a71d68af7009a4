// `rockcut replay-stop`: the early stop on precision replayed on a recorded pass signal
// (a pass's signals CSV): where the cut would have stopped at a target, what it would
// have reported there and how much of the cut it would have saved, next to the whole
// record's answer. How a target is chosen from cuts already run (docs/cutting.md).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/cutting/cut_signal.h"
#include "core/io/table_io.h"

namespace rockcut::cli {

namespace {

struct ReplayArgs {
  std::string signals;
  std::string dim = "3d";
  double engagement_mm = 0.0;
  std::vector<double> precision_pct{5.0};
  double min_steady_mm = PrecisionTarget{}.min_steady_travel * 1e3;
  std::string format = "table";
};

// The recorded pass, read for the stop as the cut read it (PassReading).
struct Record {
  std::vector<double> x, ft, fn, steps;
  PassReading reading;
  BlockRecord read(std::size_t n) const { return block_record(x, ft, fn, n, reading); }
};

// The pass's answer had it stopped after sample n, with the look `c` taken there.
nlohmann::ordered_json answer(const Record& r, const BlockRecord& in, std::size_t n,
                              const StopCheck& c) {
  const SignalStats t = stats(in.ft, c.window.begin, c.window.end);
  const SignalStats u = stats(in.fn, c.window.begin, c.window.end);
  return {{"cut_to_mm", r.x[n - 1] * 1e3},
          {"steps", r.steps[n - 1]},
          {"window_mm", {c.window.x_begin * 1e3, c.window.x_end * 1e3}},
          {"window_found", c.window.found},
          {"ft_mean_n", t.mean},
          {"fn_mean_n", u.mean},
          {"m", finite_or_null(u.mean != 0.0 ? t.mean / u.mean : NAN)},
          {"e_ci95_pct", finite_or_null(c.precision.e_pct)},
          {"m_ci95_pct", finite_or_null(c.precision.m_pct)},
          {"ft_drift_pct", finite_or_null(c.precision.ft_drift_pct)},
          {"verdict", c.why}};
}

void run(const ReplayArgs& a) {
  Table t;
  try {
    t = read_csv(a.signals);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  Record r;
  try {
    r.x = t.col("x").values;
    r.ft = t.col("ft").values;
    r.fn = t.col("fn").values;
    r.steps = t.col("steps").values;
  } catch (const std::out_of_range&) {
    throw UsageError(a.signals + ": not a pass signal file (columns x, ft, fn and steps)");
  }
  for (double& v : r.x) v *= 1e-3;  // mm -> m
  if (r.x.size() < 12) throw UsageError(a.signals + ": fewer than 12 samples");
  r.reading.smoothed = a.dim == "2d";
  r.reading.sample_distance = (r.x.back() - r.x.front()) / static_cast<double>(r.x.size() - 1);
  r.reading.engagement = a.engagement_mm * 1e-3;
  const std::size_t size = r.x.size();
  const BlockRecord all = r.read(size);
  if (all.x.size() < 10) throw UsageError(a.signals + ": fewer than 10 samples in the block");
  // The whole record as the cut reported it: its window and that window's precision.
  StopCheck whole;
  whole.window = steady_state_window(all.x, all.ft, r.reading.engagement);
  whole.precision = window_precision(all.ft, all.fn, whole.window);
  nlohmann::ordered_json out;
  out["signals"] = a.signals;
  out["dim"] = a.dim;
  out["engagement_mm"] = a.engagement_mm;
  out["min_steady_mm"] = a.min_steady_mm;
  out["whole"] = answer(r, all, size, whole);
  out["whole"].erase("verdict");
  nlohmann::ordered_json targets = nlohmann::ordered_json::array();
  for (double pct : a.precision_pct) {
    const PrecisionTarget target{pct, a.min_steady_mm * 1e-3};
    std::size_t n = size;
    StopCheck c;
    c.why = "the record ends before the engagement and the minimum steady travel";
    for (std::size_t k = 1; k <= size; ++k) {
      const std::optional<StopCheck> look = precision_look(r.x, r.ft, r.fn, k, r.reading, target);
      if (!look) continue;
      c = *look;
      if (c.stop) {
        n = k;
        break;
      }
    }

    nlohmann::ordered_json j{{"precision_pct", pct},
                             {"stopped_by", c.stop ? "precision" : "end of block"}};
    // Not stopped: the whole record's answer, with the last check's verdict.
    if (!c.stop) c.window = whole.window, c.precision = whole.precision;
    j.update(answer(r, n == size ? all : r.read(n), n, c));
    const double ft_whole = out["whole"]["ft_mean_n"].get<double>();
    j["ft_vs_whole_pct"] = 100.0 * (j["ft_mean_n"].get<double>() / ft_whole - 1.0);
    j["steps_saved_pct"] = 100.0 * (1.0 - r.steps[n - 1] / r.steps[size - 1]);
    targets.push_back(j);
  }
  out["targets"] = targets;
  if (a.format == "json") {
    fmt::print("{}\n", out.dump(2));
    return;
  }
  const auto& w = out["whole"];
  fmt::print("{}: whole record to {:.2f} mm: Ft {:.1f} N, M {:.3f}, E +-{} %, M +-{} %\n",
             a.signals, w["cut_to_mm"].get<double>(), w["ft_mean_n"].get<double>(),
             w["m"].get<double>(), w["e_ci95_pct"].dump(), w["m_ci95_pct"].dump());
  for (const auto& j : targets)
    fmt::print(
        "  target {:>4g} %: {:<12} at {:6.2f} mm, Ft {:+.1f} % of the whole, M {:.3f}, E +-{} %, "
        "M +-{} %, {:.0f} % of the steps saved ({})\n",
        j["precision_pct"].get<double>(), j["stopped_by"].get<std::string>(),
        j["cut_to_mm"].get<double>(), j["ft_vs_whole_pct"].get<double>(), j["m"].get<double>(),
        j["e_ci95_pct"].dump(), j["m_ci95_pct"].dump(), j["steps_saved_pct"].get<double>(),
        j["verdict"].get<std::string>());
}

}  // namespace

void add_replay_stop_command(CLI::App& app) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* c = app.add_subcommand(
      "replay-stop", "the early stop on precision replayed on a recorded pass signal (CSV)");
  c->add_option("signals", a->signals, "a pass's signals CSV (passN_signals.csv)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--dim", a->dim, "2d (forces smoothed over 0.5 mm, as a 2D cut reads them) | 3d")
      ->check(CLI::IsMember({"2d", "3d"}))
      ->capture_default_str();
  c->add_option("--engagement-mm", a->engagement_mm,
                "travel until the whole cutter is in the rock (the pass's engagement_mm; 0: "
                "10 % of the record)")
      ->capture_default_str();
  c->add_option("--precision-pct", a->precision_pct, "targets to replay (several allowed)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--min-steady-mm", a->min_steady_mm, "steady travel before a stop")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--format", a->format, "table | json")->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace rockcut::cli
