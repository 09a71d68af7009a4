// `rockcut fingerprint`: a few seconds of the engine, hashed to the last bit (a fresh 2D
// and 3D packing, a small UCS test's curve, the force signals of a short 2D and 3D cut).
// Two machines running the same commit's portable build must print the same hashes;
// docs/regression.md lists the current ones.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/base/version.h"
#include "core/cutting/cutting.h"
#include "core/io/fingerprint.h"
#include "core/lab/lab.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"

namespace rockcut::cli {

namespace {

struct FingerprintArgs {
  int threads = 0;
  std::string format = "table";
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::ordered_json packing_fingerprint(const std::string& card, double side, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const Material m = load_material(card);
  SpecimenSpec spec;
  spec.dim = m.dim;
  spec.box_hi = Vec3(side, m.dim == 3 ? side : 0.0, side);
  spec.seed = 1;
  const Specimen s = generate_specimen(m, spec, threads);
  return {{"what", fmt::format("packing {} {:g} mm seed 1", card, side * 1e3)},
          {"fingerprint", fingerprint_of(s)},
          {"value", fmt::format("{} balls, {} bonds", s.size(), s.bonds.size())},
          {"wall_s", seconds_since(t0)}};
}

nlohmann::ordered_json lab_fingerprint(const std::string& scratch, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  LabOptions o;
  o.size = 6e-3;
  o.threads = threads;
  o.cache_dir = scratch;  // a packing built afresh, not one from another build
  const LabResult r = run_lab_test(load_material("vosges-2d"), o);
  return {{"what", "UCS vosges-2d 6 mm: the stress-strain curve"},
          {"fingerprint", fingerprint_of(r.curve)},
          {"value", fmt::format("peak {:.6f} MPa, {} steps", r.peak_stress * 1e-6, r.steps)},
          {"wall_s", seconds_since(t0)}};
}

nlohmann::ordered_json cut_fingerprint(int dim, const std::string& scratch, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  CutJob job;
  job.material = load_material(dim == 3 ? "vosges-3d" : "vosges-2d");
  job.cutter.shape = dim == 3 ? "circular" : "polyline2d";
  job.fidelity = "test";
  job.cut_length = 1e-3;
  job.confinement = 10e6;
  job.threads = threads;
  job.cache_dir = scratch;
  const CutResult r = run_cut(job);
  const PassResult& p = r.passes.at(0);
  return {
      {"what", fmt::format("cut {}D test profile, DOC 1 mm, 10 MPa, 1 mm: the force signals", dim)},
      {"fingerprint", fingerprint_of(p.signals)},
      {"value", fmt::format("Ft mean {:.6f} N, {} steps", p.metrics.ft_mean, p.steps)},
      {"wall_s", seconds_since(t0)}};
}

void fingerprint(const FingerprintArgs& a) {
  namespace fs = std::filesystem;
  const OutputFormat f = parse_format(a.format);
  const fs::path scratch =
      fs::temp_directory_path() / fmt::format("rockcut-fingerprint-{}", ::getpid());
  fs::create_directories(scratch);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  try {
    rows.push_back(packing_fingerprint("vosges-2d", 6e-3, a.threads));
    rows.push_back(packing_fingerprint("vosges-3d", 3e-3, a.threads));
    rows.push_back(lab_fingerprint(scratch.string(), a.threads));
    rows.push_back(cut_fingerprint(2, scratch.string(), a.threads));
    rows.push_back(cut_fingerprint(3, scratch.string(), a.threads));
  } catch (...) {
    fs::remove_all(scratch);
    throw;
  }
  fs::remove_all(scratch);
  if (f == OutputFormat::Json)
    print_records(
        {{"numerics", kNumerics}, {"physics_version", kPhysicsVersion}, {"fingerprints", rows}}, f);
  else {
    print_records(rows, f);
    if (f == OutputFormat::Table)
      fmt::print("\nnumerics: {}; physics {}\n", kNumerics, kPhysicsVersion);
  }
}

}  // namespace

void add_fingerprint_command(CLI::App& app) {
  auto a = std::make_shared<FingerprintArgs>();
  CLI::App* c = app.add_subcommand("fingerprint",
                                   "hashes of a few seconds of the engine: equal on every machine "
                                   "running the same portable build");
  c->add_option("--threads", a->threads, "threads (the hashes do not depend on it)");
  c->add_option("--format", a->format, "table | json | csv")->capture_default_str();
  c->callback([a] { fingerprint(*a); });
}

}  // namespace rockcut::cli
