#include "core/rock/benchmark.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/base/random.h"
#include "core/engine/simulation.h"
#include "core/rock/specimen_generation.h"

namespace rockcut {

Specimen read_packing(const std::string& path, const Material& m) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open packing file");
  Specimen s;
  s.dim = 3;
  std::string line;
  std::size_t lineno = 0;
  Vec3 lo = Vec3::Constant(1e30), hi = Vec3::Constant(-1e30);
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double x, y, z, r;
    if (!(ss >> x >> y >> z >> r) || !(r > 0.0))
      throw std::runtime_error(path + ":" + std::to_string(lineno) +
                               ": expected 'x y z r' in metres");
    s.position.emplace_back(x, y, z);
    s.radius.push_back(r);
    s.zone.push_back(0);
    lo = lo.cwiseMin(Vec3(x - r, y - r, z - r));
    hi = hi.cwiseMax(Vec3(x + r, y + r, z + r));
  }
  if (s.size() == 0) throw std::runtime_error(path + ": no spheres");
  s.box_lo = lo;
  s.box_hi = hi;
  // Bond every overlapping pair: a throw-away simulation finds the candidates.
  SimulationParams p = simulation_params(m);
  p.threads = 1;
  Simulation<Space3D> sim(p);
  sim.load_specimen(s);
  sim.run(1);
  Rng rng(12345);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const ParticleArrays& balls = sim.particles();
  for (const ContactPair& c : sim.contacts()) {
    const double gap = (balls.x[c.j] - balls.x[c.i]).norm() - balls.radius[c.i] - balls.radius[c.j];
    if (gap <= 0.0)
      pairs.emplace_back(std::min(balls.id[c.i], balls.id[c.j]),
                         std::max(balls.id[c.i], balls.id[c.j]));
  }
  std::sort(pairs.begin(), pairs.end());
  const bool resample = m.negative_draw == NegativeDrawRule::Resample;
  for (const auto& [i, j] : pairs)
    s.bonds.push_back({i, j, m.bond_radius_multiplier * std::min(s.radius[i], s.radius[j]),
                       draw_strength(rng, m.bond_tensile.mean, m.bond_tensile.std, resample),
                       draw_strength(rng, m.bond_shear.mean, m.bond_shear.std, resample)});
  s.material_name = m.name;
  return s;
}

namespace {

template <class Dim>
BenchResult bench(const Specimen& s, const Material& m, std::int64_t steps, int threads,
                  const std::string& label) {
  SimulationParams p = simulation_params(m);
  p.threads = threads;
  p.local_damping = 0.7;
  p.domain_lo = s.box_lo;
  p.domain_hi = s.box_hi;
  Simulation<Dim> sim(p);
  sim.load_specimen(s);
  const double kw = 10.0 * Dim::ball_normal_stiffness(m.contact_modulus, m.radius_max);
  WallSet& w = sim.walls();
  const int bottom = w.add_wall("bottom", kw, 1.0, 0.0);
  w.add_plane(bottom, "bottom", s.box_lo, Vec3::UnitZ());
  const int top = w.add_wall("top", kw, 1.0, 0.0);
  w.add_plane(top, "top", s.box_hi, -Vec3::UnitZ());
  sim.run(10);  // set-up: first neighbour build, caches warm
  const std::int64_t rebuilds0 = sim.rebuilds();
  auto timed_step = [&] {
    const auto t = std::chrono::steady_clock::now();
    sim.step();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  std::vector<double> quiet;  // the steps that did not rebuild
  quiet.reserve(static_cast<std::size_t>(steps));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t before = sim.rebuilds();
    const double t = timed_step();
    if (sim.rebuilds() == before) quiet.push_back(t);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Rebuilds forced by a radius "change" to the same value: the quickest step with a
  // rebuild less the quickest without, over a few of each (robust to a busy machine).
  const std::int64_t forced = std::max<std::int64_t>(5, std::min<std::int64_t>(steps / 20, 50));
  double with_rebuild = std::numeric_limits<double>::max(), without = with_rebuild;
  for (std::int64_t k = 0; k < forced; ++k) {
    sim.set_radius(0, sim.particles().radius[0]);
    with_rebuild = std::min(with_rebuild, timed_step());
    without = std::min(without, timed_step());
  }
  BenchResult r;
  r.rebuild_s = std::max(0.0, with_rebuild - without);
  if (!quiet.empty()) {
    const auto mid = quiet.begin() + static_cast<std::ptrdiff_t>(quiet.size() / 2);
    std::nth_element(quiet.begin(), mid, quiet.end());
    r.quiet_step_s = *mid;
  }
  r.specimen = label;
  r.dim = Dim::kDim;
  r.particles = sim.particles().size();
  r.bonds = sim.bonds().size();
  r.contacts = sim.contacts().size();
  r.steps = steps;
  r.rebuilds = sim.rebuilds() - rebuilds0;
  r.threads = sim.threads();
  r.wall_s = wall;
  r.particle_steps_per_s = static_cast<double>(r.particles) * static_cast<double>(steps) / wall;
  r.bytes_per_step = static_cast<double>(r.bonds) * sizeof(BondedPair) * 2.0 +
                     static_cast<double>(r.contacts) * sizeof(ContactPair) * 2.0 +
                     static_cast<double>(r.bonds + r.contacts) * 9.0 * 8.0 * 2.0 +
                     static_cast<double>(r.particles) * (15.0 * 8.0 * 2.0 + 6.0 * 8.0);
  return r;
}

}  // namespace

BenchResult run_bench(const Specimen& s, const Material& m, std::int64_t steps, int threads,
                      const std::string& label) {
  return s.dim == 3 ? bench<Space3D>(s, m, steps, threads, label)
                    : bench<Plane2D>(s, m, steps, threads, label);
}

}  // namespace rockcut
