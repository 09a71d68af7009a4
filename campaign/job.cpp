#include "campaign/job.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <stdexcept>

#include "campaign/interrupt.h"
#include "campaign/records.h"
#include "core/base/version.h"
#include "core/cutting/active_surface.h"
#include "core/engine/simulation.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"
#include "core/rock/specimen_io.h"

namespace rockcut {

const std::vector<std::string>& cut_parameter_keys() {
  static const std::vector<std::string> keys = {"dim",
                                                "material",
                                                "fidelity",
                                                "seed",
                                                "cutter",
                                                "cutter_name",
                                                "edge",
                                                "diameter_mm",
                                                "chamfer_angle_deg",
                                                "chamfer_length_mm",
                                                "wearflat_mm",
                                                "back_rake_deg",
                                                "side_rake_deg",
                                                "doc_mm",
                                                "velocity_m_s",
                                                "confinement_mpa",
                                                "cut_length_mm",
                                                "block_width_mm",
                                                "block_length_mm",
                                                "setup",
                                                "confinement_loads",
                                                "pile_edge_mm",
                                                "cutter_mud",
                                                "precision_pct",
                                                "min_steady_mm"};
  return keys;
}

const std::vector<std::string>& lab_parameter_keys() {
  static const std::vector<std::string> keys = {"test", "sigma3_mpa", "size_mm",
                                                "strain_rate_per_s"};
  return keys;
}

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: {}", key, why));
}

void refuse_unknown(const Params& given, const std::set<std::string>& known, const char* kind) {
  if (!given.is_object())
    throw std::invalid_argument(fmt::format("a {} job is a map of parameters", kind));
  for (const auto& [k, v] : given.items()) {
    if (!known.count(k)) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      bad(k, fmt::format("unknown {} parameter (known: {})", kind, list));
    }
  }
}

double number(const Params& given, const std::string& key, double fallback) {
  if (!given.contains(key) || given.at(key).is_null()) return fallback;
  const auto& v = given.at(key);
  if (!v.is_number()) bad(key, fmt::format("expected a number, got {}", v.dump()));
  return v.get<double>();
}

std::string text(const Params& given, const std::string& key, const std::string& fallback) {
  if (!given.contains(key) || given.at(key).is_null()) return fallback;
  const auto& v = given.at(key);
  if (!v.is_string()) bad(key, fmt::format("expected a name, got {}", v.dump()));
  return v.get<std::string>();
}

// A key whose value is one of a set of names (`is` tells them, `values` lists them).
std::string choice(const Params& given, const std::string& key, const std::string& fallback,
                   bool (*is)(const std::string&), const char* values) {
  const std::string v = text(given, key, fallback);
  if (!is(v)) bad(key, std::string("must be ") + values);
  return v;
}

std::uint64_t seed_of(const Params& given) {
  if (!given.contains("seed")) return 1;
  const auto& v = given.at("seed");
  if (!v.is_number_integer() || v.get<long long>() < 0) bad("seed", "expected an integer >= 0");
  return v.get<std::uint64_t>();
}

Material card(const std::string& name, const std::string& dir) { return load_material(name, dir); }

std::string card_key(const Material& m) { return hash_key(material_fingerprint(m)); }

std::set<std::string> with(const std::vector<std::string>& keys, std::set<std::string> more) {
  more.insert(keys.begin(), keys.end());
  return more;
}
const std::set<std::string> kCutKeys =
    with(cut_parameter_keys(), {"kind", "material_key", "passes"});
const std::set<std::string> kLabKeys =
    with(lab_parameter_keys(), {"kind", "dim", "material", "material_key", "seed"});

// The cutter part of a CutJob from resolved (or partly resolved) parameters.
CutterParams cutter_of(const Params& p) {
  CutterParams c;
  c.shape = p.at("cutter").get<std::string>();
  c.edge = p.at("edge").get<std::string>();
  c.diameter = p.at("diameter_mm").get<double>() * 1e-3;
  if (c.shape == "rectangular") c.thickness = 10e-3;  // the study's 10 x 10 mm cutter
  if (!p.at("chamfer_angle_deg").is_null())
    c.chamfer_angle_deg = p.at("chamfer_angle_deg").get<double>();
  if (!p.at("chamfer_length_mm").is_null())
    c.chamfer_length = p.at("chamfer_length_mm").get<double>() * 1e-3;
  if (!p.at("wearflat_mm").is_null()) c.wearflat_length = p.at("wearflat_mm").get<double>() * 1e-3;
  c.back_rake_deg = p.at("back_rake_deg").get<double>();
  c.side_rake_deg = p.at("side_rake_deg").get<double>();
  return c;
}

Params resolve_passes(const Params& given, const CutterParams& cutter, bool three_d) {
  std::vector<std::pair<double, Params>> plan;  // doc, pass spec
  if (given.contains("passes") && !given.at("passes").is_null()) {
    const Params& ps = given.at("passes");
    if (!ps.is_array() || ps.empty()) bad("passes", "expected a non-empty list of passes");
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Params& e = ps[i];
      const std::string where = fmt::format("passes[{}]", i);
      if (!e.is_object()) bad(where, "each pass is a map (doc_mm, offset_mm or overlap_pct)");
      for (const auto& [k, v] : e.items())
        if (k != "doc_mm" && k != "offset_mm" && k != "overlap_pct")
          bad(where + "." + k, "unknown pass key (doc_mm, offset_mm, overlap_pct)");
      if (!e.contains("doc_mm")) bad(where + ".doc_mm", "each pass needs its depth of cut");
      if (e.contains("offset_mm") && e.contains("overlap_pct"))
        bad(where, "give offset_mm or overlap_pct, not both");
      plan.emplace_back(number(e, "doc_mm", 0.0), e);
    }
    if (given.contains("doc_mm") &&
        std::abs(number(given, "doc_mm", 0.0) - plan.front().first) > 1e-12)
      bad("doc_mm", "differs from the first pass's doc_mm; give one or the other");
  } else {
    plan.emplace_back(number(given, "doc_mm", 1.0), Params::object());
  }
  Params out = Params::array();
  double first_width = 0.0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const auto& [doc, e] = plan[i];
    if (!(doc > 0.0)) bad(fmt::format("passes[{}].doc_mm", i), "the depth of cut must be positive");
    Params r;
    r["doc_mm"] = doc;
    double offset = number(e, "offset_mm", 0.0);
    if (e.contains("overlap_pct")) {
      const double pct = number(e, "overlap_pct", 100.0);
      if (pct < 0.0 || pct > 100.0)
        bad(fmt::format("passes[{}].overlap_pct", i), "must be in 0..100");
      if (!three_d && pct != 100.0)
        bad(fmt::format("passes[{}].overlap_pct", i), "a 2D cut has no lateral offset");
      if (i == 0) first_width = 0.0;
      // Overlap is a fraction of the first pass's groove width: 0 % = side by side.
      if (first_width == 0.0) {
        const double d0 = plan.front().first * 1e-3;
        first_width = groove_width(place_cutter(cutter, d0, 0.0, 0.0, 0.0), RockProfile::flat(0.0));
      }
      offset = (1.0 - pct / 100.0) * first_width * 1e3;
      r["overlap_pct"] = pct;
    }
    if (!three_d && offset != 0.0)
      bad(fmt::format("passes[{}].offset_mm", i), "a 2D cut has no lateral offset");
    r["offset_mm"] = offset;
    out.push_back(r);
  }
  return out;
}

// dim, material and the card's fingerprint, checked against each other.
Material resolve_dim_and_material(const Params& given, const std::string& materials_dir,
                                  Params& p) {
  const std::string dim = text(given, "dim", "3d");
  if (dim != "2d" && dim != "3d") bad("dim", "must be 2d or 3d");
  p["dim"] = dim;
  const std::string material = text(given, "material", "vosges-" + dim);
  Material m = card(material, materials_dir);
  if ((m.dim == 3) != (dim == "3d"))
    bad("material", fmt::format("card '{}' is {}D but the job is {}", material, m.dim, dim));
  p["material"] = material;
  p["material_key"] = card_key(m);
  return m;
}

// The core job of (resolved) parameters, on a card already loaded.
CutJob cut_job_on(const Params& p, const Material& m) {
  CutJob job;
  job.material = m;
  job.cutter = cutter_of(p);
  job.passes.clear();
  for (const auto& e : p.at("passes"))
    job.passes.push_back(
        {e.at("doc_mm").get<double>() * 1e-3, e.at("offset_mm").get<double>() * 1e-3});
  job.velocity = p.at("velocity_m_s").get<double>();
  job.confinement = p.at("confinement_mpa").get<double>() * 1e6;
  job.fidelity = p.at("fidelity").get<std::string>();
  job.cut_length = p.at("cut_length_mm").get<double>() * 1e-3;
  job.block_width = p.at("block_width_mm").get<double>() * 1e-3;
  if (p.contains("block_length_mm"))
    job.block_length = p.at("block_length_mm").get<double>() * 1e-3;
  if (p.contains("setup")) job.setup = cut_setup(p.at("setup").get<std::string>());
  if (p.contains("confinement_loads"))
    job.confinement_loads = p.at("confinement_loads").get<std::string>();
  if (p.contains("pile_edge_mm")) job.pile_edge = p.at("pile_edge_mm").get<double>() * 1e-3;
  if (p.contains("cutter_mud")) job.cutter_mud = p.at("cutter_mud").get<std::string>();
  if (p.contains("precision_pct")) job.precision.pct = p.at("precision_pct").get<double>();
  if (p.contains("min_steady_mm"))
    job.precision.min_steady_travel = p.at("min_steady_mm").get<double>() * 1e-3;
  job.seed = p.at("seed").get<std::uint64_t>();
  return job;
}

}  // namespace

namespace {

// The resolution of each kind, giving back the card it read.
Params resolve_cut_on(const Params& given, const std::string& materials_dir, Material& m) {
  refuse_unknown(given, kCutKeys, "cut");
  Params p;
  p["kind"] = "cut";
  m = resolve_dim_and_material(given, materials_dir, p);
  const std::string dim = p["dim"].get<std::string>();
  std::string shape = text(given, "cutter", dim == "2d" ? "polyline2d" : "circular");
  if (dim == "2d" && shape == "circular") shape = "polyline2d";  // the 2D section of a cutter
  p["cutter"] = shape;
  if (given.contains("cutter_name")) p["cutter_name"] = text(given, "cutter_name", "");
  const std::string edge = text(given, "edge", "sharp");
  if (edge != "sharp" && edge != "chamfered" && edge != "blunt")
    bad("edge", "must be sharp, chamfered or blunt");
  p["edge"] = edge;
  p["diameter_mm"] = number(given, "diameter_mm", 13.0);
  // What does not apply to this edge is null, so equal jobs get equal identities.
  const bool chamfered = edge == "chamfered", blunt = edge == "blunt";
  p["chamfer_angle_deg"] = chamfered ? Params(number(given, "chamfer_angle_deg", 45.0)) : Params();
  p["chamfer_length_mm"] = chamfered ? Params(number(given, "chamfer_length_mm", 0.5)) : Params();
  if (blunt && !(number(given, "wearflat_mm", 0.0) > 0.0))
    bad("wearflat_mm", "a blunt cutter needs a wear flat > 0 mm");
  p["wearflat_mm"] = blunt ? Params(number(given, "wearflat_mm", 0.0)) : Params();
  p["back_rake_deg"] = number(given, "back_rake_deg", 15.0);
  p["side_rake_deg"] = number(given, "side_rake_deg", 0.0);
  const CutterParams cutter = cutter_of(p);
  const Params passes = resolve_passes(given, cutter, dim == "3d");
  p["doc_mm"] = passes.front().at("doc_mm");
  p["passes"] = passes;
  p["velocity_m_s"] = number(given, "velocity_m_s", 1.0);
  p["confinement_mpa"] = number(given, "confinement_mpa", 0.0);
  p["cut_length_mm"] = number(given, "cut_length_mm", 0.0);
  p["block_width_mm"] = number(given, "block_width_mm", 0.0);
  // Stored only when given, so the jobs on the profile's block keep their identities.
  if (given.contains("block_length_mm")) {
    const double length = number(given, "block_length_mm", 0.0);
    if (!(length > 0.0)) bad("block_length_mm", "the block's length must be positive");
    p["block_length_mm"] = length;
  }
  // Stored only when it is not the default block, so the block jobs keep their identities.
  const std::string setup = text(given, "setup", "block");
  try {
    if (cut_setup(setup) != CutSetup::Block) p["setup"] = setup;
  } catch (const std::invalid_argument& e) {
    bad("setup", e.what());
  }
  // What the mud loads is always stored: rows of physics before 2026.12.22.1 lack it and
  // were "touching" (the view reads them so); the mud on the cutter only when it is not
  // the study's convention (contact forces only), so those jobs keep their identities.
  p["confinement_loads"] = choice(given, "confinement_loads", default_confinement_loads(m),
                                  is_confinement_loads, kConfinementLoadsValues);
  // Where the centres rule's pile begins: stored only when above the surface, so the jobs
  // of the plain centres rule keep their identities.
  const double pile_edge = number(given, "pile_edge_mm", 0.0);
  if (!(pile_edge >= 0.0)) bad("pile_edge_mm", "the pile's edge must not lie below the surface");
  if (pile_edge > 0.0 && p["confinement_loads"] != "permeable-pile-centres")
    bad("pile_edge_mm", "only with confinement_loads: permeable-pile-centres");
  if (pile_edge > 0.0) p["pile_edge_mm"] = pile_edge;
  const std::string cutter_mud =
      choice(given, "cutter_mud", "none", is_cutter_mud, kCutterMudValues);
  if (cutter_mud != "none") p["cutter_mud"] = cutter_mud;
  // The early stop on precision: off unless asked for (docs/cutting.md, "The early stop",
  // says why), stored only when on, so the jobs that cut whole blocks keep their identities;
  // its minimum travel only when given.
  const double precision = number(given, "precision_pct", 0.0);
  if (!(precision >= 0.0)) bad("precision_pct", "must be 0 (cut the whole block) or positive");
  if (precision > 0.0) p["precision_pct"] = precision;
  if (given.contains("min_steady_mm")) {
    const double travel = number(given, "min_steady_mm", 0.0);
    if (!(travel > 0.0)) bad("min_steady_mm", "the steady travel before a stop must be positive");
    if (precision > 0.0) p["min_steady_mm"] = travel;
  }
  const std::string fidelity = text(given, "fidelity", "quick");
  fidelity_profile(fidelity);  // throws for an unknown profile, naming the known ones
  p["fidelity"] = fidelity;
  p["seed"] = seed_of(given);
  // The profile's defaults made explicit, so the stored row says what ran.
  const CutJob job = cut_job_on(p, m);
  validate_job(job);
  const CutBlock b = plan_cut_block(job);
  p["cut_length_mm"] = b.cut_length * 1e3;
  p["block_width_mm"] = b.width * 1e3;
  return p;
}

Params resolve_lab_on(const Params& given, const std::string& materials_dir, Material& m) {
  refuse_unknown(given, kLabKeys, "lab");
  Params p;
  p["kind"] = "lab";
  m = resolve_dim_and_material(given, materials_dir, p);
  const double sigma3 = number(given, "sigma3_mpa", 0.0);
  if (sigma3 < 0.0) bad("sigma3_mpa", "must not be negative");
  const std::string test = text(given, "test", sigma3 > 0.0 ? "triaxial" : "ucs");
  if (test != "ucs" && test != "triaxial") bad("test", "must be ucs or triaxial");
  if (test == "ucs" && sigma3 > 0.0) bad("sigma3_mpa", "a UCS test has no confinement");
  if (test == "triaxial" && !(sigma3 > 0.0)) bad("sigma3_mpa", "a triaxial test needs sigma3 > 0");
  p["test"] = test;
  p["sigma3_mpa"] = sigma3;
  const double given_size = number(given, "size_mm", 0.0);
  const double size_mm = given_size > 0.0 ? given_size : default_lab_size(m.dim) * 1e3;
  p["size_mm"] = size_mm;
  const double rate = number(given, "strain_rate_per_s", 0.0);
  p["strain_rate_per_s"] = rate > 0.0 ? rate : default_strain_rate(m.dim, size_mm * 1e-3);
  p["seed"] = seed_of(given);
  return p;
}

Params resolve_on(const std::string& kind, const Params& given, const std::string& materials_dir,
                  Material& m) {
  if (kind == "cut") return resolve_cut_on(given, materials_dir, m);
  if (kind == "lab") return resolve_lab_on(given, materials_dir, m);
  throw std::invalid_argument("kind: must be cut or lab");
}

}  // namespace

Params resolve_cut_params(const Params& given, const std::string& materials_dir) {
  Material m;
  return resolve_cut_on(given, materials_dir, m);
}

Params resolve_lab_params(const Params& given, const std::string& materials_dir) {
  Material m;
  return resolve_lab_on(given, materials_dir, m);
}

std::string job_id(const Params& resolved) {
  return hash_key(resolved.dump() + "|physics " + kPhysicsVersion);
}

namespace {

LabOptions lab_options_from(const Params& p) {
  LabOptions o;
  o.sigma3 = p.at("sigma3_mpa").get<double>() * 1e6;
  o.size = p.at("size_mm").get<double>() * 1e-3;
  o.strain_rate = p.at("strain_rate_per_s").get<double>();
  o.seed = p.at("seed").get<std::uint64_t>();
  return o;
}

}  // namespace

ResolvedJob resolve_job(const std::string& kind, const Params& given,
                        const std::string& materials_dir) {
  ResolvedJob j;
  Material m;
  j.params = resolve_on(kind, given, materials_dir, m);
  j.id = job_id(j.params);
  if (kind == "cut") {
    j.cut = cut_job_on(j.params, m);
    j.specimen_key = cut_specimen_key(*j.cut);
    const CutCost c = estimate_cut_cost(*j.cut);
    j.estimate = {
        c.particle_steps, c.seconds, c.seconds_earliest,
        c.particles,      c.steps,   estimate_generation_seconds(static_cast<double>(c.particles))};
  } else {
    j.lab = LabJob{m, lab_options_from(j.params)};
    j.specimen_key = lab_specimen_key(m, j.lab->options);
    // Lab tests: ~5 M particle-steps/s per thread in 3D, ~8 M in 2D (the 2-core dev box).
    const double cost = estimate_lab_particle_steps(m, j.lab->options);
    const double seconds = cost / (m.dim == 3 ? 5e6 : 8e6);
    j.estimate = {cost,    seconds,
                  seconds, 0,
                  0,       estimate_generation_seconds(estimate_lab_particles(m, j.lab->options))};
  }
  return j;
}

void prepare_job_specimen(const ResolvedJob& j, int threads, const std::string& cache_dir) {
  if (j.cut) {
    CutJob job = *j.cut;
    job.threads = threads;
    job.cache_dir = cache_dir;
    cut_specimen(job);
    return;
  }
  LabOptions o = j.lab->options;
  o.threads = threads;
  o.cache_dir = cache_dir;
  lab_specimen(j.lab->material, o);
}

std::string file_checksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the file to checksum it");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return "fnv1a64:" + hash_key(bytes);
}

namespace {

void add_file(JobOutcome& o, const std::string& kind, int pass, const Params& path) {
  if (!path.is_string()) return;
  const std::string f = path.get<std::string>();
  o.files.push_back({kind, pass, f, file_checksum(f)});
}

void run_cut_job(const CutJob& planned, const JobContext& ctx, JobOutcome& o) {
  CutJob job = planned;
  job.threads = ctx.threads;
  job.cache_dir = ctx.cache_dir;
  if (ctx.snapshots && !ctx.out_dir.empty()) job.snapshot_dir = ctx.out_dir + "/snapshots";
  const double n = static_cast<double>(job.passes.size());
  if (ctx.on_progress)
    job.on_progress = [&ctx, n](int pass, double done, double total) {
      ctx.on_progress(((pass - 1) + (total > 0.0 ? done / total : 1.0)) / n);
    };
  const CutResult r = run_cut(job);
  const Params rec = cut_record(job, r);
  for (const auto& pass : rec.at("passes")) o.pass_rows.push_back(pass);
  for (const char* k :
       {"particles", "bonds", "block_mm", "cut_length_mm", "dt_s", "steps", "confinement_steps",
        "cracks_confinement", "balls_escaped", "threads", "wall_s", "specimen_key", "fidelity",
        "cutter_normal_stiffness_n_per_m", "cutter_friction"})
    o.run[k] = rec.at(k);
  // The edge the centres rule used: the job's or, when it set none, the card's (the
  // job's parameters alone do not say; the results view reads this).
  if (rec.contains("pile_edge_mm")) o.run["pile_edge_mm"] = rec.at("pile_edge_mm");
  if (!ctx.out_dir.empty()) {
    const Params files = write_cut_files(job, r, ctx.out_dir);
    for (std::size_t i = 0; i < files.size(); ++i) {
      const int pass = static_cast<int>(i) + 1;
      add_file(o, "signals_h5", pass, files[i].value("signals", Params()));
      add_file(o, "signals_csv", pass, files[i].value("signals_csv", Params()));
      add_file(o, "plot", pass, files[i].value("plot", Params()));
    }
  }
  for (const PassResult& pass : r.passes)
    for (const auto& [what, path] : pass.snapshots)
      add_file(o, "snapshot_" + what, pass.pass, path);
}

void run_lab_job(const LabJob& planned, const JobContext& ctx, JobOutcome& o) {
  const Material& m = planned.material;
  LabOptions opt = planned.options;
  opt.threads = ctx.threads;
  opt.cache_dir = ctx.cache_dir;
  if (ctx.on_progress)
    opt.on_progress = [&ctx, &opt](double strain, double) {
      ctx.on_progress(std::min(1.0, strain / opt.max_strain));
    };
  const LabResult r = run_lab_test(m, opt);
  o.lab_row = lab_record(r, m);
  for (const char* k : {"particles", "bonds", "dt_s", "steps", "threads", "wall_s", "specimen_key"})
    o.run[k] = o.lab_row.at(k);
  if (!ctx.out_dir.empty()) {
    const Params files = write_lab_files(r, ctx.out_dir);
    add_file(o, "curve_csv", 0, files.value("csv", Params()));
    add_file(o, "curve_h5", 0, files.value("hdf5", Params()));
    add_file(o, "plot", 0, files.value("plot", Params()));
  }
}

}  // namespace

JobOutcome execute_job(const ResolvedJob& j, const JobContext& ctx) {
  JobOutcome o;
  try {
    if (j.cut)
      run_cut_job(*j.cut, ctx, o);
    else
      run_lab_job(*j.lab, ctx, o);
    o.ok = true;
  } catch (const Interrupted&) {
    throw;  // not the job's failure: the runner puts it back to pending
  } catch (const SimulationError& e) {
    o.error = e.what(), o.error_kind = "simulation";
  } catch (const std::invalid_argument& e) {
    o.error = e.what(), o.error_kind = "input";
  } catch (const MaterialError& e) {
    o.error = e.what(), o.error_kind = "input";
  } catch (const std::exception& e) {
    o.error = e.what(), o.error_kind = "exception";
  }
  if (!o.ok) o.pass_rows.clear(), o.lab_row = Params(), o.files.clear();
  return o;
}

}  // namespace rockcut
