#include "core/cutting/cutter_calibration.h"

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <yaml-cpp/yaml.h>

#include <boost/math/tools/minima.hpp>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/cutting/cutting.h"
#include "core/rock/target_file.h"

namespace rockcut {

namespace {

[[noreturn]] void refuse(const std::string& path, const YAML::Node& at, const std::string& key,
                         const std::string& why) {
  throw std::runtime_error(fmt::format("{}:{}: key '{}': {}", path, at.Mark().line + 1, key, why));
}

double number_at(const std::string& path, const YAML::Node& map, const std::string& key) {
  const YAML::Node v = map[key];
  if (!v) refuse(path, map, key, "missing");
  try {
    return v.as<double>();
  } catch (const YAML::Exception&) {
    refuse(path, v, key, "not a number");
  }
}

void only_keys(const std::string& path, const YAML::Node& map, const std::string& where,
               const std::vector<std::string>& known) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), k) == known.end())
      refuse(path, kv.first, where + k, "unknown key");
  }
}

}  // namespace

bool is_cutting_target(const std::string& name_or_path) {
  try {
    const YAML::Node root = YAML::LoadFile(target_file(name_or_path));
    return root.IsMap() && root["kind"] && root["kind"].as<std::string>() == "cutting";
  } catch (const YAML::Exception&) {
    return false;  // the lab loader reports what is wrong with it
  }
}

CuttingTarget load_cutting_target(const std::string& name_or_path) {
  std::string path;
  const YAML::Node root = load_target_yaml(name_or_path, "cutting target", path);
  if (!root.IsMap()) throw std::runtime_error(path + ": a cutting target is a map");
  only_keys(path, root, "",
            {"name", "kind", "source", "held_out", "cutter", "fidelity", "confinement_loads",
             "cutter_mud", "seeds", "fit", "friction_range", "pile_edge_range_mm", "points"});
  if (!root["kind"] || root["kind"].as<std::string>() != "cutting")
    refuse(path, root, "kind", "must be 'cutting' (lab targets go to --target lab-...)");
  CuttingTarget t;
  t.path = path;
  t.name = root["name"] ? root["name"].as<std::string>() : name_or_path;
  t.source = root["source"] ? root["source"].as<std::string>() : "";
  if (const YAML::Node c = root["cutter"]) {
    only_keys(path, c, "cutter.", {"shape", "edge", "back_rake_deg", "side_rake_deg"});
    if (c["shape"]) t.cutter.shape = c["shape"].as<std::string>();
    if (c["edge"]) t.cutter.edge = c["edge"].as<std::string>();
    if (c["back_rake_deg"]) t.cutter.back_rake_deg = number_at(path, c, "back_rake_deg");
    if (c["side_rake_deg"]) t.cutter.side_rake_deg = number_at(path, c, "side_rake_deg");
  }
  if (root["fidelity"]) {
    t.fidelity = root["fidelity"].as<std::string>();
    try {
      fidelity_profile(t.fidelity);
    } catch (const std::invalid_argument& e) {
      refuse(path, root["fidelity"], "fidelity", e.what());
    }
  }
  // A key whose value is one of a set of names (`is` tells them, `values` lists them).
  auto choice = [&](const char* key, std::string& to, bool (*is)(const std::string&),
                    const char* values) {
    if (!root[key]) return;
    to = root[key].as<std::string>();
    if (!is(to)) refuse(path, root[key], key, std::string("must be ") + values);
  };
  choice("confinement_loads", t.confinement_loads, is_confinement_loads, kConfinementLoadsValues);
  choice("cutter_mud", t.cutter_mud, is_cutter_mud, kCutterMudValues);
  if (const YAML::Node s = root["seeds"]) {
    if (!s.IsSequence() || s.size() < 2) refuse(path, s, "seeds", "a list of two seeds or more");
    t.seeds.clear();
    for (const auto& v : s) t.seeds.push_back(v.as<std::uint64_t>());
  }
  // A search range [min, max] with 0 <= min < max, times `unit` (SI).
  auto range = [&](const YAML::Node& r, const char* key, double unit, double& lo, double& hi) {
    if (!r.IsSequence() || r.size() != 2) refuse(path, r, key, "[min, max]");
    lo = r[0].as<double>() * unit;
    hi = r[1].as<double>() * unit;
    if (!(lo >= 0.0 && hi > lo)) refuse(path, r, key, "needs 0 <= min < max");
  };
  if (const YAML::Node r = root["friction_range"])
    range(r, "friction_range", 1.0, t.friction_min, t.friction_max);
  if (const YAML::Node f = root["fit"]) {
    t.fit = f.as<std::string>();
    if (t.fit != "friction" && t.fit != "pile_edge")
      refuse(path, f, "fit", "friction or pile_edge");
  }
  if (const YAML::Node r = root["pile_edge_range_mm"]) {
    if (t.fit != "pile_edge") refuse(path, r, "pile_edge_range_mm", "only with fit: pile_edge");
    range(r, "pile_edge_range_mm", 1e-3, t.pile_edge_min, t.pile_edge_max);
  }
  if (t.fit == "pile_edge") {
    if (!root["pile_edge_range_mm"])
      refuse(path, root["fit"], "pile_edge_range_mm", "fit: pile_edge needs the range to search");
    if (t.confinement_loads != "permeable-pile-centres")
      refuse(path, root["fit"], "fit",
             "pile_edge needs confinement_loads: permeable-pile-centres (the rule it belongs to)");
  }
  const YAML::Node pts = root["points"];
  if (!pts || !pts.IsSequence() || pts.size() == 0)
    refuse(path, root, "points", "a list of reference points");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node p = pts[i];
    const std::string where = fmt::format("points[{}].", i);
    only_keys(path, p, where, {"confinement_mpa", "doc_mm", "e_mpa", "m"});
    CuttingTargetPoint q;
    q.confinement = number_at(path, p, "confinement_mpa") * 1e6;
    q.doc = number_at(path, p, "doc_mm") * 1e-3;
    q.e = number_at(path, p, "e_mpa") * 1e6;
    q.m = number_at(path, p, "m");
    if (!(q.confinement >= 0 && q.doc > 0 && q.e > 0 && q.m > 0))
      refuse(path, p, where.substr(0, where.size() - 1),
             "needs confinement >= 0 and positive doc, E and M");
    t.points.push_back(q);
  }
  return t;
}

double cutting_objective(const CuttingTarget& t, const std::vector<double>& e,
                         const std::vector<double>& m) {
  double j = 0.0;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    // A cut that lost the rock (E or M <= 0) is as far as it gets.
    const double le = e[i] > 0 ? std::log(e[i] / t.points[i].e) : 10.0;
    const double lm = m[i] > 0 ? std::log(m[i] / t.points[i].m) : 10.0;
    j += le * le + lm * lm;
  }
  return j;
}

void search_cutting_parameter(const CuttingTarget& t, int max_evaluations,
                              const std::function<double(double)>& objective) {
  // Brent's method: golden sections and parabolic steps, to about 1/64 of the range.
  // It evaluates once before its iterations, one evaluation each: max_evaluations in all.
  std::uintmax_t iterations = static_cast<std::uintmax_t>(std::max(3, max_evaluations) - 1);
  // Its tolerance has an absolute floor (2^-bits / 4): the edge is searched in mm, not
  // m, lest a range of 2e-3 count as found at the first evaluation.
  const double unit = t.fit == "pile_edge" ? 1e-3 : 1.0;
  boost::math::tools::brent_find_minima([&](double u) { return objective(u * unit); },
                                        t.fit_min() / unit, t.fit_max() / unit, 7, iterations);
}

Material with_cutting_parameter(const Material& card, const CuttingTarget& t, double x) {
  Material m = card;
  (t.fit == "pile_edge" ? m.pile_edge : m.cutter_friction) = x;
  return m;
}

CutterCalibrationResult calibrate_cutter_contact(const Material& card, const CuttingTarget& t,
                                                 const CutterCalibrationOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CutterCalibrationResult out;
  const std::size_t np = t.points.size(), ns = t.seeds.size();
  auto evaluate = [&](double x) {
    const Material m = with_cutting_parameter(card, t, x);
    for (const CutterEvaluation& e : out.history)
      if (e.friction == m.cutter_friction && e.pile_edge == m.pile_edge) return e.objective;
    const auto te = std::chrono::steady_clock::now();
    std::vector<double> e(np * ns), a(np * ns);
    // One cut a task, one thread each: the results do not depend on the thread count.
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              o.threads > 0 ? static_cast<std::size_t>(o.threads)
                                            : tbb::this_task_arena::max_concurrency());
    tbb::parallel_for(std::size_t{0}, np * ns, [&](std::size_t k) {
      const CuttingTargetPoint& p = t.points[k / ns];
      CutJob job;
      job.material = m;
      job.cutter = t.cutter;
      job.passes = {{p.doc, 0.0}};
      job.confinement = p.confinement;
      job.fidelity = t.fidelity;
      job.confinement_loads = t.confinement_loads;
      job.cutter_mud = t.cutter_mud;
      job.seed = t.seeds[k % ns];
      job.threads = 1;
      job.cache_dir = o.cache_dir;
      const CutResult r = run_cut(job);
      const PassResult& pr = r.passes.at(0);
      e[k] = pr.metrics.ft_mean / (pr.ac > 0 ? pr.ac : pr.ac_nominal);
      a[k] = pr.metrics.ft_mean / pr.metrics.fn_mean;
    });
    CutterEvaluation ev;
    ev.friction = m.cutter_friction;
    ev.pile_edge = m.pile_edge;
    for (std::size_t i = 0; i < np; ++i) {
      double se = 0, sm = 0, qe = 0, qm = 0;
      for (std::size_t s = 0; s < ns; ++s) se += e[i * ns + s], sm += a[i * ns + s];
      const double me = se / static_cast<double>(ns), mm = sm / static_cast<double>(ns);
      for (std::size_t s = 0; s < ns; ++s)
        qe += std::pow(e[i * ns + s] - me, 2), qm += std::pow(a[i * ns + s] - mm, 2);
      ev.e.push_back(me);
      ev.m.push_back(mm);
      ev.e_sd.push_back(std::sqrt(qe / static_cast<double>(ns - 1)));
      ev.m_sd.push_back(std::sqrt(qm / static_cast<double>(ns - 1)));
    }
    ev.objective = cutting_objective(t, ev.e, ev.m);
    ev.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
    out.history.push_back(ev);
    if (o.on_evaluation) o.on_evaluation(ev, static_cast<int>(out.history.size()));
    return ev.objective;
  };
  search_cutting_parameter(t, o.max_evaluations, evaluate);
  out.best = out.history.front();
  for (const CutterEvaluation& e : out.history)
    if (e.objective < out.best.objective) out.best = e;
  out.material = card;
  out.material.cutter_friction = out.best.friction;
  out.material.pile_edge = out.best.pile_edge;
  out.optimiser =
      fmt::format("Brent's minimisation (Boost.Math brent_find_minima, 7 bits) on the {}",
                  t.fit == "pile_edge" ? "pile's edge" : "friction");
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace rockcut
