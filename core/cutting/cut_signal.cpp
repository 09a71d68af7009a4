#include "core/cutting/cut_signal.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rockcut {

std::vector<double> moving_average(const std::vector<double>& v, std::size_t n) {
  if (n == 0 || n % 2 == 0) {
    throw std::invalid_argument(
        fmt::format("moving_average: window must be odd and positive, got {}", n));
  }
  const std::size_t size = v.size();
  std::vector<double> out(size);
  const std::size_t half = n / 2;
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t k = std::min({half, i, size - 1 - i});
    double sum = 0.0;
    for (std::size_t j = i - k; j <= i + k; ++j) sum += v[j];
    out[i] = sum / static_cast<double>(2 * k + 1);
  }
  return out;
}

std::vector<double> smoothed_2d_force(const std::vector<double>& v, double sample_distance) {
  return moving_average(v, 2 * static_cast<std::size_t>(0.25e-3 / sample_distance) + 1);
}

namespace {

std::size_t samples_of(double fraction, std::size_t intervals) {
  const double s = std::round(std::max(0.0, fraction) * static_cast<double>(intervals));
  return static_cast<std::size_t>(s);
}

// First index i with x[i] >= value (x increasing); x.size() when none.
std::size_t first_at_or_after(const std::vector<double>& x, double value) {
  return static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), value) - x.begin());
}

// Suffix sums over [d, E) of t, t^2, y, t*y, y^2 for the least-squares line y(t).
struct SuffixSums {
  std::vector<double> t, tt, y, ty, yy;
  explicit SuffixSums(std::size_t n) : t(n + 1), tt(n + 1), y(n + 1), ty(n + 1), yy(n + 1) {}
};

// Centred moments of [d, E) from suffix sums.
struct TailFit {
  double m = 0, mean_y = 0, mean_t = 0, ctt = 0, cty = 0, cyy = 0;
  double slope() const { return ctt > 0 ? cty / ctt : 0.0; }
  double residual_ss() const {
    const double ss = cyy - (ctt > 0 ? cty * cty / ctt : 0.0);
    return std::max(ss, 0.0);
  }
};

TailFit tail_fit(const SuffixSums& s, std::size_t d, std::size_t end) {
  TailFit f;
  f.m = static_cast<double>(end - d);
  f.mean_t = s.t[d] / f.m;
  f.mean_y = s.y[d] / f.m;
  f.ctt = s.tt[d] - s.t[d] * f.mean_t;
  f.cty = s.ty[d] - s.t[d] * f.mean_y;
  f.cyy = s.yy[d] - s.y[d] * f.mean_y;
  return f;
}

double mm(double metres_from_start) { return metres_from_start * 1e3; }

SteadyWindow make_window(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  SteadyWindow w;
  w.begin = begin;
  w.end = end;
  w.x_begin = x[begin];
  w.x_end = x[end - 1];
  return w;
}

void check_window(const SteadyWindow& w, std::size_t size, const char* who) {
  if (w.begin >= w.end || w.end > size) {
    throw std::invalid_argument(fmt::format(
        "{}: window [{}, {}) is empty or outside the {} samples", who, w.begin, w.end, size));
  }
}

void check_signal(const std::vector<double>& x, const std::vector<double>& ft) {
  const std::size_t n = x.size();
  if (ft.size() != n) {
    throw std::invalid_argument(
        fmt::format("steady_state_window: {} positions but {} force samples", n, ft.size()));
  }
  if (n < 2) throw std::invalid_argument("steady_state_window: fewer than 2 samples");
  for (std::size_t i = 1; i < n; ++i) {
    if (!(x[i] > x[i - 1])) {
      throw std::invalid_argument(
          fmt::format("steady_state_window: positions not strictly increasing at sample {}", i));
    }
  }
}

// The smoothed force over [0, end) centred on its mean, against the position normalised
// to [0, 1], as suffix sums: well-conditioned least-squares lines of every tail.
struct CentredSignal {
  SuffixSums sums;
  double mean = 0.0;   // of the smoothed force over [0, end)
  double scale = 0.0;  // its largest magnitude
};

CentredSignal centred_signal(const std::vector<double>& x, const std::vector<double>& y_raw,
                             std::size_t end) {
  const double x0 = x.front(), length = x.back() - x0;
  CentredSignal c{SuffixSums(end)};
  for (std::size_t i = 0; i < end; ++i) c.mean += y_raw[i];
  c.mean /= static_cast<double>(end);
  SuffixSums& sums = c.sums;
  for (std::size_t i = end; i-- > 0;) {
    const double t = (x[i] - x0) / length;
    const double y = y_raw[i] - c.mean;
    c.scale = std::max(c.scale, std::abs(y_raw[i]));
    sums.t[i] = sums.t[i + 1] + t;
    sums.tt[i] = sums.tt[i + 1] + t * t;
    sums.y[i] = sums.y[i + 1] + y;
    sums.ty[i] = sums.ty[i + 1] + t * y;
    sums.yy[i] = sums.yy[i + 1] + y * y;
  }
  return c;
}

// MSER about the tail's least-squares line over the starts [lo, hi]. The start is the
// first forward minimum of the MSER curve over a look-ahead (no start up to that later
// has a lower value), not its global minimum: that would jump past any single large chip
// later in the cut, since cutting the record just after it also lowers the scatter.
std::size_t mser_start(const CentredSignal& c, std::size_t lo, std::size_t hi, std::size_t end,
                       std::size_t lookahead) {
  std::vector<double> mser(hi - lo + 1);
  for (std::size_t d = lo; d <= hi; ++d) {
    const TailFit f = tail_fit(c.sums, d, end);
    mser[d - lo] = f.residual_ss() / (f.m * f.m);
  }
  // Below round-off, values count as equal (a noise-free plateau starts at lo).
  const double tiny = 1e-13 * c.scale * c.scale / static_cast<double>(end - hi);
  for (std::size_t d = lo; d <= hi; ++d) {
    bool minimum = true;
    for (std::size_t k = d + 1; k <= std::min(hi, d + lookahead); ++k) {
      if (mser[k - lo] < mser[d - lo] - tiny) {
        minimum = false;
        break;
      }
    }
    if (minimum) return d;
  }
  return hi;
}

// The smallest and largest block mean from each start on (block k covers [k, k + block)).
struct BlockExtremes {
  std::vector<double> min, max;
};

BlockExtremes block_extremes(const CentredSignal& c, std::size_t block, std::size_t end) {
  const std::size_t n_blocks = end - block + 1;
  BlockExtremes e{std::vector<double>(n_blocks + 1, std::numeric_limits<double>::infinity()),
                  std::vector<double>(n_blocks + 1, -std::numeric_limits<double>::infinity())};
  for (std::size_t k = n_blocks; k-- > 0;) {
    const double b = (c.sums.y[k] - c.sums.y[k + block]) / static_cast<double>(block) + c.mean;
    e.min[k] = std::min(e.min[k + 1], b);
    e.max[k] = std::max(e.max[k + 1], b);
  }
  return e;
}

}  // namespace

SteadyWindow steady_state_window(const std::vector<double>& x, const std::vector<double>& ft,
                                 double engagement_distance) {
  return steady_state_window(x, ft, engagement_distance, SteadyWindowOptions{});
}

SteadyWindow steady_state_window(const std::vector<double>& x, const std::vector<double>& ft,
                                 double engagement_distance, const SteadyWindowOptions& opt) {
  check_signal(x, ft);
  const std::size_t n = x.size();
  const std::size_t intervals = n - 1;
  const double x0 = x.front();
  const double length = x.back() - x0;
  if (!(engagement_distance > 0)) engagement_distance = opt.default_engagement_fraction * length;

  const std::size_t half_smooth = samples_of(opt.smoothing_fraction / 2, intervals);
  const std::vector<double> y_raw = moving_average(ft, 2 * half_smooth + 1);

  // 1. Window end.
  const std::size_t margin = std::min(samples_of(opt.end_margin_fraction, intervals), n - 2);
  const std::size_t end = n - margin;
  const std::size_t block =
      std::clamp<std::size_t>(samples_of(opt.block_fraction, intervals), 1, end);

  auto fallback = [&](const std::string& why) {
    const double x_fb = x0 + (1.0 - opt.fallback_fraction) * length;
    const std::size_t begin = std::min(first_at_or_after(x, x_fb), end - 1);
    SteadyWindow w = make_window(x, begin, end);
    w.found = false;
    w.method = fmt::format("fallback-last-{:g}%", 100 * opt.fallback_fraction);
    w.note = why;
    return w;
  };

  // 2. Allowed starts [lo, hi]; the window keeps at least one stationarity block.
  const std::size_t lo = first_at_or_after(x, x0 + engagement_distance);
  // Last sample at or before max_start_fraction of the record (x[0] always qualifies).
  const double x_hi = x0 + opt.max_start_fraction * length;
  std::size_t hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), x_hi) - x.begin());
  hi = std::min(hi == 0 ? 0 : hi - 1, end - block);
  if (lo > hi) {
    return fallback(
        fmt::format("engagement distance {:.3g} mm leaves no start before {:g} % of the record",
                    mm(engagement_distance), 100 * opt.max_start_fraction));
  }

  const CentredSignal c = centred_signal(x, y_raw, end);
  const SuffixSums& sums = c.sums;
  const double y_mean = c.mean;

  // 3. MSER about the tail's least-squares line.
  const std::size_t lookahead =
      std::max<std::size_t>(1, samples_of(opt.mser_lookahead_fraction, intervals));
  const std::size_t d0 = mser_start(c, lo, hi, end, lookahead);

  // 4. First steady start from d0: block-mean band and trend.
  const BlockExtremes blocks = block_extremes(c, block, end);
  const std::vector<double>& block_min = blocks.min;
  const std::vector<double>& block_max = blocks.max;
  double band_dev = 0.0, trend_dev = 0.0;  // relative, at the last candidate examined
  for (std::size_t s = d0; s <= hi; ++s) {
    const TailFit f = tail_fit(sums, s, end);
    const double mean = f.mean_y + y_mean;
    if (!(mean > 0)) {
      band_dev = trend_dev = std::numeric_limits<double>::infinity();
      continue;  // Ft is positive in a cut; no relative band about a mean <= 0
    }
    band_dev = std::max(block_max[s] - mean, mean - block_min[s]) / mean;
    const double t_first = (x[s] - x0) / length, t_last = (x[end - 1] - x0) / length;
    trend_dev = std::abs(f.slope()) *
                std::max(std::abs(t_first - f.mean_t), std::abs(t_last - f.mean_t)) / mean;
    if (band_dev <= opt.tolerance && trend_dev <= opt.tolerance) {
      SteadyWindow w = make_window(x, s, end);
      w.found = true;
      w.method = "mser+band";
      const char* by = s > d0 ? "band/trend check" : d0 > lo ? "MSER" : "engagement distance";
      w.note = fmt::format(
          "start {:.3f} mm set by {} (engagement floor {:.3f} mm, MSER {:.3f} mm); "
          "block means within {:.1f} %, trend within {:.1f} % of the mean",
          mm(x[s] - x0), by, mm(x[lo] - x0), mm(x[d0] - x0), 100 * band_dev, 100 * trend_dev);
      return w;
    }
  }
  if (std::isinf(band_dev)) {
    return fallback(fmt::format("no steady start before {:g} % of the record: mean Ft <= 0",
                                100 * opt.max_start_fraction));
  }
  return fallback(fmt::format(
      "no steady start before {:g} % of the record: at {:.3f} mm the block means spread "
      "{:.1f} % and the trend {:.1f} % about the mean (tolerance {:g} %)",
      100 * opt.max_start_fraction, mm(x[hi] - x0), 100 * band_dev, 100 * trend_dev,
      100 * opt.tolerance));
}

SignalStats stats(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  if (begin > end || end > v.size()) {
    throw std::invalid_argument(
        fmt::format("stats: range [{}, {}) outside the {} samples", begin, end, v.size()));
  }
  SignalStats s;
  s.n = end - begin;
  if (s.n == 0) return s;
  double sum = 0.0;
  s.max = s.min = v[begin];
  for (std::size_t i = begin; i < end; ++i) {
    sum += v[i];
    s.max = std::max(s.max, v[i]);
    s.min = std::min(s.min, v[i]);
  }
  s.mean = sum / static_cast<double>(s.n);
  if (s.n > 1) {
    double ss = 0.0;
    for (std::size_t i = begin; i < end; ++i) ss += (v[i] - s.mean) * (v[i] - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(s.n - 1));
  }
  return s;
}

double rate_per_mm(const std::vector<double>& x, const std::vector<double>& cumulative,
                   const SteadyWindow& w, double mm_per_x_unit) {
  if (cumulative.size() != x.size()) {
    throw std::invalid_argument(
        fmt::format("rate_per_mm: {} positions but {} counts", x.size(), cumulative.size()));
  }
  check_window(w, x.size(), "rate_per_mm");
  const double distance_mm = (x[w.end - 1] - x[w.begin]) * mm_per_x_unit;
  if (distance_mm == 0.0) return 0.0;
  return (cumulative[w.end - 1] - cumulative[w.begin]) / distance_mm;
}

CutMetrics cut_metrics(const std::vector<double>& x, const std::vector<double>& ft,
                       const std::vector<double>& fn, const std::vector<double>& fl,
                       const std::vector<double>& cracks, const SteadyWindow& w,
                       double active_area) {
  const std::size_t n = x.size();
  if (ft.size() != n || fn.size() != n || fl.size() != n || cracks.size() != n) {
    throw std::invalid_argument(
        fmt::format("cut_metrics: signal sizes differ (x {}, Ft {}, Fn {}, Fl {}, cracks {})", n,
                    ft.size(), fn.size(), fl.size(), cracks.size()));
  }
  check_window(w, n, "cut_metrics");
  if (!(active_area > 0) || !std::isfinite(active_area)) {
    throw std::invalid_argument(
        fmt::format("cut_metrics: active area must be positive and finite, got {}", active_area));
  }
  const SignalStats t = stats(ft, w.begin, w.end);
  const SignalStats nn = stats(fn, w.begin, w.end);
  const SignalStats l = stats(fl, w.begin, w.end);
  CutMetrics c;
  c.ft_mean = t.mean;
  c.ft_std = t.std;
  c.ft_max = t.max;
  c.fn_mean = nn.mean;
  c.fn_std = nn.std;
  c.fn_max = nn.max;
  c.fl_mean = l.mean;
  c.fl_std = l.std;
  c.fl_max = l.max;
  c.e = t.mean / active_area;
  c.s = nn.mean / active_area;
  c.m = nn.mean != 0.0 ? t.mean / nn.mean : std::numeric_limits<double>::quiet_NaN();
  c.cracks_penetration = cracks[w.begin] - cracks.front();
  c.cracks_per_mm = rate_per_mm(x, cracks, w);
  c.precision = window_precision(ft, fn, w);
  return c;
}

WindowPrecision window_precision(const std::vector<double>& ft, const std::vector<double>& fn,
                                 const SteadyWindow& w, std::size_t batches, double level) {
  if (ft.size() != fn.size())
    throw std::invalid_argument(
        fmt::format("window_precision: Ft has {} samples, Fn {}", ft.size(), fn.size()));
  check_window(w, ft.size(), "window_precision");
  if (batches < 2 || !(level > 0.0 && level < 1.0))
    throw std::invalid_argument(
        fmt::format("window_precision: need 2 or more batches and a level in (0, 1), got {} and {}",
                    batches, level));
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  WindowPrecision p;
  p.ft_half = p.fn_half = p.e_pct = p.m_pct = p.ft_drift_pct = p.ft_drift_half_pct = kNaN;
  const std::size_t n = w.end - w.begin, b = n / batches;
  if (n >= 2) {
    // Least-squares slope against the sample index (samples are equally spaced).
    const double c = 0.5 * static_cast<double>(n - 1);
    double sy = 0.0, sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double u = static_cast<double>(i) - c;
      sy += ft[w.begin + i];
      sxy += u * ft[w.begin + i];
      sxx += u * u;
    }
    const double mean = sy / static_cast<double>(n);
    if (mean != 0.0)
      p.ft_drift_pct = 100.0 * (sxy / sxx) * static_cast<double>(n - 1) / std::abs(mean);
  }
  if (b < 2) return p;
  p.batches = batches;
  p.batch_size = b;
  // The remainder is dropped at the start, next to the transient the window cut off.
  const std::size_t first = w.end - batches * b;
  std::vector<double> mt(batches), mn(batches);
  for (std::size_t k = 0; k < batches; ++k) {
    double st = 0.0, sn = 0.0;
    for (std::size_t i = first + k * b; i < first + (k + 1) * b; ++i) st += ft[i], sn += fn[i];
    mt[k] = st / static_cast<double>(b);
    mn[k] = sn / static_cast<double>(b);
  }
  const auto kd = static_cast<double>(batches);
  auto mean_of = [&](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / kd;
  };
  auto sd_of = [&](const std::vector<double>& v, double mean) {
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / (kd - 1.0));
  };
  const double t = boost::math::quantile(boost::math::students_t(kd - 1.0), 0.5 + level / 2.0);
  const double ft_mean = mean_of(mt), fn_mean = mean_of(mn);
  if (batches >= 3 && ft_mean != 0.0) {
    // The drift's half-width from the batch means' least-squares line (k - 2 degrees of
    // freedom): batch means are nearly independent where samples are not.
    const double c = 0.5 * (kd - 1.0);
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t k = 0; k < batches; ++k) {
      const double u = static_cast<double>(k) - c;
      sxy += u * mt[k];
      sxx += u * u;
    }
    const double slope = sxy / sxx;  // N per batch
    double ssr = 0.0;
    for (std::size_t k = 0; k < batches; ++k) {
      const double e = mt[k] - ft_mean - slope * (static_cast<double>(k) - c);
      ssr += e * e;
    }
    const double se = std::sqrt(ssr / (kd - 2.0) / sxx);
    const double t2 = boost::math::quantile(boost::math::students_t(kd - 2.0), 0.5 + level / 2.0);
    // Per batch -> over the window's n - 1 sample spacings, as ft_drift_pct.
    p.ft_drift_half_pct =
        100.0 * t2 * se / static_cast<double>(b) * static_cast<double>(n - 1) / std::abs(ft_mean);
  }
  p.ft_half = t * sd_of(mt, ft_mean) / std::sqrt(kd);
  p.fn_half = t * sd_of(mn, fn_mean) / std::sqrt(kd);
  p.e_pct = ft_mean != 0.0 ? 100.0 * p.ft_half / std::abs(ft_mean) : kNaN;
  if (fn_mean != 0.0 && ft_mean != 0.0) {
    const double m = ft_mean / fn_mean;
    std::vector<double> r(batches);
    for (std::size_t k = 0; k < batches; ++k) r[k] = mt[k] - m * mn[k];
    const double m_half = t * sd_of(r, 0.0) / std::sqrt(kd) / std::abs(fn_mean);
    p.m_pct = 100.0 * m_half / std::abs(m);
  }
  return p;
}

std::size_t stop_check_every(double sample_distance, const PrecisionTarget& target) {
  return static_cast<std::size_t>(
      std::max<long long>(1, std::llround(target.check_travel / sample_distance)));
}

StopCheck precision_stop(const std::vector<double>& x, const std::vector<double>& ft,
                         const std::vector<double>& fn, double engagement_distance,
                         const PrecisionTarget& target) {
  StopCheck c;
  if (!(target.pct > 0.0)) {
    c.why = "no precision target";
    return c;
  }
  if (x.size() < 10) {
    c.why = "record too short";
    return c;
  }
  c.window = steady_state_window(x, ft, engagement_distance);
  if (!c.window.found) {
    c.why = "no steady window yet";
    return c;
  }
  const double travel = c.window.x_end - c.window.x_begin;
  if (travel < target.min_steady_travel) {
    c.why =
        fmt::format("steady window {:.2f} mm of {:g} mm", mm(travel), mm(target.min_steady_travel));
    return c;
  }
  c.precision = window_precision(ft, fn, c.window);
  const WindowPrecision& p = c.precision;
  if (p.batches == 0) {
    c.why = "window too short to batch";
  } else if (p.drifting()) {
    c.why = fmt::format("Ft drifting by {:.0f} % over the window", p.ft_drift_pct);
  } else if (!(p.e_pct <= target.pct && p.m_pct <= target.pct)) {
    c.why = fmt::format("E +-{:.1f} %, M +-{:.1f} % (target {:g} %)", p.e_pct, p.m_pct, target.pct);
  } else {
    c.stop = true;
    c.why = "precision reached";
  }
  return c;
}

BlockRecord block_record(const std::vector<double>& x, const std::vector<double>& ft,
                         const std::vector<double>& fn, std::size_t n, const PassReading& reading) {
  n = std::min({n, x.size(), ft.size(), fn.size()});
  const auto end = static_cast<std::ptrdiff_t>(n);
  const auto first = std::lower_bound(x.begin(), x.begin() + end, 0.0) - x.begin();
  auto read = [&](const std::vector<double>& v) {
    std::vector<double> head(v.begin(), v.begin() + end);
    if (reading.smoothed) head = smoothed_2d_force(head, reading.sample_distance);
    return std::vector<double>(head.begin() + first, head.end());
  };
  return {std::vector<double>(x.begin() + first, x.begin() + end), read(ft), read(fn)};
}

std::optional<StopCheck> precision_look(const std::vector<double>& x, const std::vector<double>& ft,
                                        const std::vector<double>& fn, std::size_t n,
                                        const PassReading& reading, const PrecisionTarget& target) {
  if (!(target.pct > 0.0) || n == 0 || n > x.size() ||
      n % stop_check_every(reading.sample_distance, target) != 0 ||
      x[n - 1] < reading.engagement + target.min_steady_travel)
    return std::nullopt;
  const BlockRecord in = block_record(x, ft, fn, n, reading);
  return precision_stop(in.x, in.ft, in.fn, reading.engagement, target);
}

bool WindowPrecision::drifting(double practical_pct) const {
  if (!std::isfinite(ft_drift_pct) || !std::isfinite(ft_drift_half_pct)) return false;
  return std::abs(ft_drift_pct) > ft_drift_half_pct && std::abs(ft_drift_pct) > practical_pct;
}

}  // namespace rockcut
