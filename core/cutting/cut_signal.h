// Post-processing of the signals a cut records (brief section 5, "What a cut records"
// and "Quantities"): smoothing, the automatic steady-state window, window statistics,
// crack rates and the per-cut metrics E, S and M.
//
// Conventions. A cut records samples at a fixed sampling distance: `x` is the cutter
// position, strictly increasing, in metres (SI, as the engine) unless a function says
// otherwise; forces are in N (2D forces per 1 m of thickness, as recorded). Sample
// windows are half-open index ranges [begin, end).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace rockcut {

// Centred moving average over a window of `n` samples (`n` odd; n = 1 returns a copy).
// Near the ends the window shrinks symmetrically to the samples available on both sides
// (sample i averages v[i-k .. i+k] with k = min(n/2, i, size-1-i)), so the ends stay
// centred: a constant and a straight line come back unchanged, ends included, and the
// first and last samples are kept as they are. O(size * n), summed directly (no running
// sum, so no drift). Throws std::invalid_argument for an even `n` or n = 0.
std::vector<double> moving_average(const std::vector<double>& v, std::size_t n);

// The forces a 2D cut's metrics read: recorded forces per metre of thickness fluctuate
// grain by grain, so the brief smooths them over 0.5 mm of travel (moving_average over
// 2 x floor(0.25 mm / sample_distance) + 1 samples). 3D forces are read as recorded.
std::vector<double> smoothed_2d_force(const std::vector<double>& v, double sample_distance);

struct SteadyWindow {
  std::size_t begin = 0, end = 0;  // sample range [begin, end)
  double x_begin = 0, x_end = 0;   // x[begin], x[end - 1]
  std::string method;              // "mser+band" or "fallback-last-50%"
  bool found = false;              // false: no steady state was detected (fallback)
  std::string note;                // what set the start, or why detection failed
};

// Tuning of steady_state_window; the defaults are those documented below.
struct SteadyWindowOptions {
  double smoothing_fraction = 0.02;           // moving-average width, fraction of the record length
  double block_fraction = 0.15;               // L, the stationarity block, fraction of the record
  double tolerance = 0.15;                    // band half-width, relative to the window mean
  double max_start_fraction = 0.70;           // no start found before this -> fallback
  double fallback_fraction = 0.50;            // the fallback keeps the last 50 % of the record
  double end_margin_fraction = 0.02;          // samples dropped at the end of the record
  double default_engagement_fraction = 0.10;  // used when engagement_distance <= 0
  double mser_lookahead_fraction = 0.15;      // see step 3
};

// Automatic steady-state window of a cut: after the initial peak and the transient in
// which the cutter engages fully (and, under confinement, the crushed ribbon forms).
//
// Method ("mser+band"), on y = Ft smoothed by moving_average over `smoothing_fraction`
// of the record (odd sample count, at least 1):
//  1. The window ends at the end of the record less `end_margin_fraction` of it (the
//     caller excludes the approach to the far wall by where the record stops).
//  2. The start may not precede x[0] + engagement_distance (the distance over which the
//     cutter enters the rock, e.g. the cutter's extent along the cut at the DOC; <= 0
//     gives `default_engagement_fraction` of the record) nor follow
//     `max_start_fraction` of the record.
//  3. Candidate start d0 by MSER, the marginal standard error rule of transient
//     deletion (White 1997; Hoad, Robinson & Davies 2010): MSER(d) = SS(d)/(E-d)^2,
//     SS(d) the sum of squared residuals of y[d..E) about its own least-squares line in
//     x. Cutting a sample off lowers MSER when its residual exceeds about sqrt(2) times
//     the scatter of the rest, so the ramp, the initial peak and a slow ribbon build-up
//     are removed down to a level set by the signal's own fluctuation (chipping
//     sawtooth or crushing noise), with no absolute threshold. Residuals about a line
//     rather than the mean, so that a slow drift of the plateau (judged in step 4) does
//     not push the start late. d0 is the first forward minimum of MSER(d) — no allowed
//     start up to `mser_lookahead_fraction` of the record later has a lower value —
//     not the global minimum: the global one jumps past any single large chip later in
//     the cut (cutting just after it also lowers the scatter), throwing away most of a
//     good window.
//  4. The start is the first s >= d0 at which the rest y[s..E) is steady: (a) band:
//     every mean of y over a block of L = `block_fraction` of the record lying wholly
//     in [s, E) is within +-tolerance of T(s), the mean of y[s..E), with T(s) > 0;
//     (b) trend: the least-squares line of y[s..E) stays within +-tolerance of T(s) at
//     both ends of the window. (a) is the suggested running-mean band check; on its own
//     it is lenient with a short, high initial peak (a 3 mm block hides 1 mm of peak:
//     on the tests' chipping signal it starts at the engagement floor, inside the peak,
//     with the mean 3 % and the std 20 % high), which is why step 3 places the start; (b) rejects a
//     signal that keeps rising or falling over a short tail, which the band alone accepts.
//  5. No such s up to `max_start_fraction`: found = false, method
//     "fallback-last-50%", the window the last `fallback_fraction` of the record
//     (same end), and `note` says which check failed.
// x must be strictly increasing, at a (near-)constant sampling distance; sizes equal.
// Throws std::invalid_argument otherwise or for fewer than 2 samples.
SteadyWindow steady_state_window(const std::vector<double>& x, const std::vector<double>& ft,
                                 double engagement_distance);
SteadyWindow steady_state_window(const std::vector<double>& x, const std::vector<double>& ft,
                                 double engagement_distance, const SteadyWindowOptions& opt);

struct SignalStats {
  double mean = 0, std = 0, max = 0, min = 0;  // std: sample standard deviation (n - 1)
  std::size_t n = 0;
};

// Statistics of v[begin, end). std is the sample standard deviation (0 for n = 1); an
// empty range gives all zeros with n = 0. Throws std::invalid_argument for
// begin > end or end > v.size().
SignalStats stats(const std::vector<double>& v, std::size_t begin, std::size_t end);

// Cracks per mm in the window from a cumulative count signal:
// (cumulative[end-1] - cumulative[begin]) / (x[end-1] - x[begin]), the distance taken in
// mm with `mm_per_x_unit` millimetres per unit of x (1000: x in metres). 0 for a
// one-sample window. Throws std::invalid_argument for mismatched sizes or a window that
// is empty or outside the signal.
double rate_per_mm(const std::vector<double>& x, const std::vector<double>& cumulative,
                   const SteadyWindow& w, double mm_per_x_unit = 1e3);

// How well a window pins the mean forces down. The samples of a cut are serially
// correlated (a chip or a crushing event spans many samples), so their standard error
// would be far too small; the estimator is non-overlapping batch means (Schmeiser 1982;
// Law & Kelton, "Simulation Modeling and Analysis", ch. 9): the window is cut into
// `batches` consecutive batches of equal size (the remainder dropped at the window's
// start), the batch means are taken as independent, and the half-width is
// t(level, k - 1) x sd(batch means) / sqrt(k). With k = 10 batches (Schmeiser's 10-30,
// the low end because a window holds 50-200 samples), a batch spans 0.5-2 mm of travel,
// longer than a chip at the DOCs cut here. M = mean Ft / mean Fn is a ratio of means: its
// half-width is the ratio estimator's, from the batch residuals Ft_j - M Fn_j divided by
// mean Fn. E = Ft/Ac with a fixed Ac, so E's relative half-width is Ft's.
struct WindowPrecision {
  std::size_t batches = 0, batch_size = 0;  // 0 batches: the window is too short
  double ft_half = 0, fn_half = 0;          // N, half-widths of the window means
  double e_pct = 0, m_pct = 0;              // 100 x half-width / mean, for E and M
  // How far the window is from stationary: the change of Ft's least-squares line from
  // the window's first sample to its last, in % of mean Ft. Batch means assume a
  // stationary window; a drift of the order of e_pct or more says the interval is not
  // the whole story (a cut whose force still rises, docs/cutting-experiments.md, E5).
  double ft_drift_pct = 0;
  // 95 % half-width of that drift, from the least-squares line through the batch means
  // (t with k - 2 degrees of freedom); NaN with fewer than 3 batches.
  double ft_drift_half_pct = 0;
  // The window is not steady: its drift is both significant (larger than its
  // half-width) and larger than `practical_pct` of mean Ft. A single chip late in an
  // atmospheric cut tilts the line too, but its batch means scatter as much, so it is
  // not significant; a pile that keeps growing is (E5). 10 % is two thirds of the
  // window detector's band (15 %): a drift below it moves the window mean by < 5 %.
  bool drifting(double practical_pct = kSteadyDriftPct) const;
  static constexpr double kSteadyDriftPct = 10.0;
};

// Batch-means half-widths of mean Ft, mean Fn, E and M over window `w`, and Ft's drift
// (see WindowPrecision). NaN half-widths, with batches = 0, for a window shorter than
// 2 x `batches` samples (the drift is computed from 2 samples on). Throws std::invalid_argument for
// mismatched sizes, a window outside the signals, fewer than 2 batches or a level outside (0, 1).
WindowPrecision window_precision(const std::vector<double>& ft, const std::vector<double>& fn,
                                 const SteadyWindow& w, std::size_t batches = 10,
                                 double level = 0.95);

// When a cut may stop before the end of its block: its answer is known well enough.
struct PrecisionTarget {
  // The 95 % half-width of E and of M, in % of each, below which the cut stops; 0 never.
  double pct = 0.0;
  // The steady window must span this much travel (m) first. Batch means need batches
  // longer than the force's correlation (a chip, a crushing event): 5 mm gives 10
  // batches of 0.5 mm, more than a chip's length at the DOCs cut here (0.5-1.5 mm).
  double min_steady_travel = 5e-3;
  // The check runs once per this much travel, not at every sample: each look is a chance
  // to stop on a batch scatter that happens to be low, which narrows the stopped interval
  // below its nominal 95 % (docs/cutting.md, "The early stop").
  double check_travel = 1e-3;
};

// Samples between two checks of a record sampled every `sample_distance` (at least 1): a
// cut checks when its sample count is a multiple of it.
std::size_t stop_check_every(double sample_distance, const PrecisionTarget& target);

struct StopCheck {
  bool stop = false;
  SteadyWindow window;
  WindowPrecision precision;
  std::string why;  // the condition not met yet, or "precision reached"
};

// Whether a cut whose record so far is (x, ft, fn) may stop: a steady window was found
// (steady_state_window with its defaults, as the cut's metrics take it), it spans at least
// `min_steady_travel`, its Ft is not drifting (WindowPrecision::drifting), and the batch
// means' 95 % half-widths of E and M are both at most `pct` %. The check reads only the
// signals, so a cut stops at the same sample on any thread count. Signals as for
// steady_state_window (2D: already smoothed); `x` in metres.
StopCheck precision_stop(const std::vector<double>& x, const std::vector<double>& ft,
                         const std::vector<double>& fn, double engagement_distance,
                         const PrecisionTarget& target);

// How a pass's record is read for the early stop.
struct PassReading {
  double sample_distance = 0.0;  // m between two samples
  bool smoothed = false;         // 2D: forces through smoothed_2d_force
  double engagement = 0.0;       // m of travel until the whole cutter is in the rock
};

// A pass's first n samples as its metrics read them: from the block's entry face on
// (x >= 0, x in metres), the forces smoothed by smoothed_2d_force where the reading says
// so (2D), as recorded otherwise (3D).
struct BlockRecord {
  std::vector<double> x, ft, fn;
};
BlockRecord block_record(const std::vector<double>& x, const std::vector<double>& ft,
                         const std::vector<double>& fn, std::size_t n, const PassReading& reading);

// The early stop's look after a pass's first n samples (x, ft, fn as recorded), the one
// rule a cut applies while it runs and `rockcut replay-stop` replays: a look is taken
// only with a target, at every stop_check_every-th sample, once the travel has passed the
// engagement plus the minimum steady travel; it is precision_stop on block_record. Empty
// where no look is taken.
std::optional<StopCheck> precision_look(const std::vector<double>& x, const std::vector<double>& ft,
                                        const std::vector<double>& fn, std::size_t n,
                                        const PassReading& reading, const PrecisionTarget& target);

// E = Ft/Ac, S = Fn/Ac, M = Ft/Fn, from the window means; in Pa for forces in N and Ac
// in m^2 (2D: forces per 1 m thickness with Ac = d x 1 m).
struct CutMetrics {
  double ft_mean = 0, ft_std = 0, ft_max = 0;
  double fn_mean = 0, fn_std = 0, fn_max = 0;
  double fl_mean = 0, fl_std = 0, fl_max = 0;  // Fl as recorded (signed): max, not max |Fl|
  double e = 0, s = 0, m = 0;                  // M is NaN when fn_mean is 0
  double cracks_penetration = 0;  // cracks[begin] - cracks[0]: formed before the window
  double cracks_per_mm = 0;       // rate_per_mm over the window
  WindowPrecision precision;      // window_precision with its defaults
};

// Metrics of one cut over window `w` of the raw (or, for 2D, already smoothed) signals.
// `x` in metres (cracks per mm as rate_per_mm with its default). Throws
// std::invalid_argument for mismatched sizes, an empty window or one outside the
// signals, or an active_area that is not positive and finite.
CutMetrics cut_metrics(const std::vector<double>& x, const std::vector<double>& ft,
                       const std::vector<double>& fn, const std::vector<double>& fl,
                       const std::vector<double>& cracks, const SteadyWindow& w,
                       double active_area);

}  // namespace rockcut
