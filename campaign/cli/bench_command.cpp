#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <chrono>
#include <memory>
#include <vector>

#include "campaign/cli/commands.h"
#include "campaign/output.h"
#include "core/rock/benchmark.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"
#include "core/rock/specimen_io.h"

namespace rockcut::cli {

namespace {

struct BenchArgs {
  std::string packing;
  std::string specimen;
  std::string material = "vosges-3d";
  std::string material_2d = "vosges-2d";
  std::int64_t steps = 2000;
  int threads = 0;
  std::string format = "table";
};

// STREAM triad (a = b + s c) on arrays far larger than the caches: the machine's
// attainable memory bandwidth, to say how close the kernel comes to it.
double stream_triad_gb_s(int threads) {
  const std::size_t n = 16u << 20;  // 3 x 128 MiB
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  tbb::task_arena arena(threads);
  double best = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                            a[i] = b[i] + 3.0 * c[i];
                        });
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 3.0 * 8.0 * static_cast<double>(n) / s * 1e-9);
  }
  return best;
}

nlohmann::ordered_json to_json(const BenchResult& r, double stream) {
  nlohmann::ordered_json j;
  j["specimen"] = r.specimen;
  j["dim"] = r.dim;
  j["particles"] = r.particles;
  j["bonds"] = r.bonds;
  j["contacts"] = r.contacts;
  j["steps"] = r.steps;
  j["threads"] = r.threads;
  j["wall_s"] = r.wall_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["neighbour_rebuilds"] = r.rebuilds;
  j["rebuild_ms"] = r.rebuild_s * 1e3;
  j["quiet_step_ms"] = r.quiet_step_s * 1e3;  // median step without a rebuild
  const double traffic = r.bytes_per_step * static_cast<double>(r.steps) / r.wall_s * 1e-9;
  j["estimated_traffic_gb_s"] = traffic;
  if (stream > 0.0) {
    j["stream_triad_gb_s"] = stream;
    j["fraction_of_bandwidth"] = traffic / stream;
  }
  return j;
}

Specimen generated(const Material& m, double side) {
  SpecimenSpec spec;
  spec.dim = m.dim;
  spec.box_hi = Vec3(side, m.dim == 3 ? side : 0.0, side);
  spec.seed = 1;
  return cached_or_generated(m, spec, 0, default_specimen_cache_dir());
}

void run(const BenchArgs& a) {
  const OutputFormat f = parse_format(a.format);
  if (a.steps <= 0) throw UsageError("--steps must be positive");
  std::vector<int> threads;
  if (a.threads > 0)
    threads = {a.threads};
  else
    threads = {1, tbb::this_task_arena::max_concurrency()};
  if (threads.size() == 2 && threads[1] == 1) threads.pop_back();
  std::vector<std::pair<std::string, Specimen>> specimens;
  const Material m3 = load_material(a.material);
  if (!a.packing.empty() && !a.specimen.empty())
    throw UsageError("give --packing or --specimen, not both");
  if (!a.packing.empty()) {
    specimens.emplace_back("packing " + a.packing, read_packing(a.packing, m3));
  } else if (!a.specimen.empty()) {
    specimens.emplace_back("specimen " + a.specimen, load_specimen(a.specimen));
  } else {
    // About 30,000 spheres and 4,000 disks at the cards' sizes and reached porosity.
    const Material m2 = load_material(a.material_2d);
    specimens.emplace_back("generated 3d 12.5 mm cube", generated(m3, 12.5e-3));
    specimens.emplace_back("generated 2d 26 mm square", generated(m2, 26e-3));
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (int t : threads) {
    const double stream = stream_triad_gb_s(t);
    for (const auto& [label, s] : specimens) {
      const Material& m = s.dim == 3 ? m3 : load_material(a.material_2d);
      out.push_back(to_json(run_bench(s, m, a.steps, t, label), stream));
    }
  }
  print_records(out.size() == 1 ? out[0] : out, f);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* c = app.add_subcommand(
      "bench", "particle-steps per second of the bonded kernel (set-up not timed)");
  c->add_option("--packing", args->packing,
                "a packing file ('x y z r' per line, m); every overlapping pair is bonded")
      ->check(CLI::ExistingFile);
  c->add_option("--specimen", args->specimen,
                "a saved specimen (HDF5, e.g. from the specimen cache) with its own bonds")
      ->check(CLI::ExistingFile);
  c->add_option("--material", args->material, "card for the 3D contact and bond laws")
      ->capture_default_str();
  c->add_option("--steps", args->steps, "timed steps")->capture_default_str();
  c->add_option("--threads", args->threads, "threads (default: 1 and all cores)");
  c->add_option("--format", args->format, "table | json | csv")->capture_default_str();
  c->callback([args] { run(*args); });
}

}  // namespace rockcut::cli
