#include "campaign/ensemble_stats.h"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace rockcut {

SampleSummary summarize(const std::vector<double>& x) {
  SampleSummary s;
  s.n = x.size();
  if (x.empty()) return s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  return s;
}

TestResult welch_t_test(const SampleSummary& a, const SampleSummary& b) {
  if (a.n < 2 || b.n < 2) throw std::invalid_argument("welch_t_test: each sample needs n >= 2");
  const double va = a.sd * a.sd / static_cast<double>(a.n),
               vb = b.sd * b.sd / static_cast<double>(b.n);
  TestResult r;
  if (va + vb == 0.0) {  // no spread on either side: equal or not, nothing to estimate
    r.p = a.mean == b.mean ? 1.0 : 0.0;
    r.statistic = a.mean == b.mean ? 0.0 : HUGE_VAL;
    return r;
  }
  r.statistic = (a.mean - b.mean) / std::sqrt(va + vb);
  // Welch-Satterthwaite.
  r.df = (va + vb) * (va + vb) /
         (va * va / static_cast<double>(a.n - 1) + vb * vb / static_cast<double>(b.n - 1));
  const boost::math::students_t t(r.df);
  r.p = 2.0 * boost::math::cdf(boost::math::complement(t, std::abs(r.statistic)));
  return r;
}

TestResult paired_t_test(const std::vector<double>& d) {
  if (d.size() < 2) throw std::invalid_argument("paired_t_test: needs n >= 2 differences");
  const SampleSummary s = summarize(d);
  TestResult r;
  r.df = static_cast<double>(s.n - 1);
  if (s.sd == 0.0) {
    r.p = s.mean == 0.0 ? 1.0 : 0.0;
    r.statistic = s.mean == 0.0 ? 0.0 : HUGE_VAL;
    return r;
  }
  r.statistic = s.mean / (s.sd / std::sqrt(static_cast<double>(s.n)));
  const boost::math::students_t t(r.df);
  r.p = 2.0 * boost::math::cdf(boost::math::complement(t, std::abs(r.statistic)));
  return r;
}

namespace {

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

std::vector<double> absolute_deviations(const std::vector<double>& x) {
  const double m = median(x);
  std::vector<double> d;
  d.reserve(x.size());
  for (double v : x) d.push_back(std::abs(v - m));
  return d;
}

}  // namespace

TestResult brown_forsythe_test(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2)
    throw std::invalid_argument("brown_forsythe_test: each sample needs n >= 2");
  const std::vector<double> za = absolute_deviations(a), zb = absolute_deviations(b);
  const SampleSummary sa = summarize(za), sb = summarize(zb);
  const double na = static_cast<double>(sa.n), nb = static_cast<double>(sb.n), n = na + nb;
  const double grand = (na * sa.mean + nb * sb.mean) / n;
  const double between =
      na * (sa.mean - grand) * (sa.mean - grand) + nb * (sb.mean - grand) * (sb.mean - grand);
  const double within = (na - 1.0) * sa.sd * sa.sd + (nb - 1.0) * sb.sd * sb.sd;
  TestResult r;
  r.df = n - 2.0;
  if (within == 0.0) {
    r.p = between == 0.0 ? 1.0 : 0.0;
    r.statistic = between == 0.0 ? 0.0 : HUGE_VAL;
    return r;
  }
  r.statistic = between / (within / r.df);
  const boost::math::fisher_f f(1.0, r.df);
  r.p = boost::math::cdf(boost::math::complement(f, r.statistic));
  return r;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> adj(m);
  double running = 0.0;  // adjusted p-values never decrease along the sorted order
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adj[order[k]] = running;
  }
  return adj;
}

double minimum_detectable_change(double sd, std::size_t na, std::size_t nb, double alpha,
                                 double power) {
  if (na < 2 || nb < 2)
    throw std::invalid_argument("minimum_detectable_change: each sample needs n >= 2");
  const boost::math::students_t t(static_cast<double>(na + nb - 2));
  const double z = boost::math::quantile(t, 1.0 - alpha / 2.0) + boost::math::quantile(t, power);
  return z * sd * std::sqrt(1.0 / static_cast<double>(na) + 1.0 / static_cast<double>(nb));
}

double minimum_detectable_shift(double sd_diff, std::size_t n, double alpha, double power) {
  if (n < 2) throw std::invalid_argument("minimum_detectable_shift: needs n >= 2 pairs");
  const boost::math::students_t t(static_cast<double>(n - 1));
  const double z = boost::math::quantile(t, 1.0 - alpha / 2.0) + boost::math::quantile(t, power);
  return z * sd_diff / std::sqrt(static_cast<double>(n));
}

double t_interval_half_width(const SampleSummary& s, double level) {
  if (s.n < 2) return NAN;
  const boost::math::students_t t(static_cast<double>(s.n - 1));
  return boost::math::quantile(t, 0.5 + level / 2.0) * s.sd / std::sqrt(static_cast<double>(s.n));
}

std::size_t replicates_for_half_width(double sd, double half_width, double level) {
  if (!(sd >= 0.0) || !std::isfinite(sd) || !(half_width > 0.0) || !std::isfinite(half_width) ||
      !(level > 0.0 && level < 1.0))
    throw std::invalid_argument(
        "replicates_for_half_width: needs sd >= 0, half_width > 0 and 0 < level < 1");
  // The normal quantile gives a lower bound (t > z at every df); the t's excess over it
  // shrinks like 1/n, so a few steps up from there find the answer.
  const double z =
      boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + level / 2.0);
  const double lower = std::ceil(std::pow(z * sd / half_width, 2));
  std::size_t n = lower > 1e12 ? static_cast<std::size_t>(1e12)
                               : std::max<std::size_t>(2, static_cast<std::size_t>(lower));
  while (boost::math::quantile(boost::math::students_t(static_cast<double>(n - 1)),
                               0.5 + level / 2.0) *
             sd / std::sqrt(static_cast<double>(n)) >
         half_width)
    ++n;
  return n;
}

PrecisionPlan precision_plan(const SampleSummary& s, double target_pct, double level) {
  PrecisionPlan p;
  if (s.n < 2 || !(std::abs(s.mean) > 0.0)) return p;
  p.half_width_pct = 100.0 * t_interval_half_width(s, level) / std::abs(s.mean);
  if (target_pct > 0.0)
    p.replicates_needed =
        replicates_for_half_width(s.sd, target_pct / 100.0 * std::abs(s.mean), level);
  return p;
}

}  // namespace rockcut
