#include "core/cutting/cutting.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "core/cutting/confinement.h"
#include "core/engine/simulation.h"
#include "core/io/vtk_writer.h"
#include "core/rock/specimen_generation.h"
#include "core/rock/specimen_io.h"

namespace rockcut {

namespace {

const std::vector<FidelityProfile>& profiles() {
  static const std::vector<FidelityProfile> p = [] {
    std::vector<FidelityProfile> v;
    FidelityProfile thesis;
    thesis.name = "thesis";
    thesis.description = "the study's resolution: R 0.1-0.3 mm, 3D block 25 x 8 mm, 2D 40 x 15 mm";
    v.push_back(thesis);
    FidelityProfile standard = thesis;
    standard.name = "standard";
    standard.description = "grains x2 (3D) / x1.5 (2D), the study's blocks and cut lengths";
    standard.radius_multiplier_3d = 2.0;
    standard.radius_multiplier_2d = 1.5;
    standard.sample_distance = 0.1e-3;
    v.push_back(standard);
    FidelityProfile quick = thesis;
    quick.name = "quick";
    quick.description = "grains x3 (3D) / x2 (2D), 3D block 16 mm long cut over 10 mm";
    quick.radius_multiplier_3d = 3.0;
    quick.radius_multiplier_2d = 2.0;
    quick.block_length_3d = 16e-3;
    quick.cut_length_3d = 10e-3;
    quick.sample_distance = 0.1e-3;
    v.push_back(quick);
    FidelityProfile test = quick;
    test.name = "test";
    test.description = "for unit tests only: grains x4 (3D) / x3 (2D), short blocks";
    test.radius_multiplier_3d = 4.0;
    test.radius_multiplier_2d = 3.0;
    test.block_length_3d = 12e-3;
    test.cut_length_3d = 5e-3;
    test.block_length_2d = 20e-3;
    test.block_height_2d = 8e-3;
    test.cut_length_2d = 10e-3;
    test.sample_distance = 0.1e-3;
    v.push_back(test);
    return v;
  }();
  return p;
}

}  // namespace

const FidelityProfile& fidelity_profile(const std::string& name) {
  for (const FidelityProfile& p : profiles())
    if (p.name == name) return p;
  std::string known;
  for (const FidelityProfile& p : profiles()) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument(fmt::format("unknown fidelity '{}' (known: {})", name, known));
}

std::vector<std::string> fidelity_names() {
  std::vector<std::string> n;
  for (const FidelityProfile& p : profiles()) n.push_back(p.name);
  return n;
}

// The 2D chain costs little next to a step; the 3D lamp's depth buffers do not.
int effective_confinement_interval(const CutJob& job) {
  if (job.confinement_interval > 0) return job.confinement_interval;
  return job.material.dim == 2 ? 20 : 200;
}

bool is_confinement_loads(const std::string& name) {
  return name == "touching" || name == "bonded" || name == "below-surface" ||
         name == "permeable-pile" || name == "permeable-pile-centres" || name == "compacted";
}

std::string default_confinement_loads(const Material& card) {
  return card.pile_edge > 0.0 ? "permeable-pile-centres" : kDefaultConfinementLoads;
}

bool in_debris_pile(double z, double radius, double surface, bool by_centre, double edge) {
  return by_centre ? z > surface + edge : z - radius > surface;
}

double debris_surface_at(const RockProfile& rock, double x, double y, double cut_end, double top) {
  return x < cut_end ? rock.height_at(y) : top;
}

double effective_pile_edge(const CutJob& job) {
  if (job.confinement_loads != "permeable-pile-centres") return job.pile_edge;
  return job.pile_edge > 0.0 ? job.pile_edge : job.material.pile_edge;
}

bool is_cutter_mud(const std::string& name) {
  return name == "none" || name == "uncovered" || name == "pile";
}

void validate_job(const CutJob& job) {
  const FidelityProfile& f = fidelity_profile(job.fidelity);
  if (job.passes.empty()) throw std::invalid_argument("a cut needs at least one pass");
  const double height = job.material.dim == 3 ? f.block_height_3d : f.block_height_2d;
  for (const CutPass& p : job.passes) {
    if (!(p.doc > 0.0)) throw std::invalid_argument("doc: the depth of cut must be positive");
    if (p.doc >= 0.5 * height)
      throw std::invalid_argument(
          fmt::format("doc: {:g} mm must stay below half the {:g} mm block height ({:g} mm)",
                      p.doc * 1e3, height * 1e3, 0.5 * height * 1e3));
    validate(job.cutter, p.doc);
  }
  if (!(job.velocity > 0.0)) throw std::invalid_argument("velocity must be positive");
  if (job.confinement < 0.0) throw std::invalid_argument("confinement must not be negative");
  if (job.cut_length < 0.0) throw std::invalid_argument("cut length must not be negative");
  if (!(job.debris_contact_gap >= 0.0 && job.debris_contact_gap <= 0.25))
    throw std::invalid_argument(
        "debris contact gap: a fraction of the smallest radius in [0, 0.25]");
  if (job.block_length < 0.0) throw std::invalid_argument("block length must not be negative");
  if (!is_confinement_loads(job.confinement_loads))
    throw std::invalid_argument(std::string("confinement_loads: must be ") +
                                kConfinementLoadsValues);
  if (!(job.pile_edge >= 0.0 && effective_pile_edge(job) < height))
    throw std::invalid_argument(
        fmt::format("pile_edge_mm: must lie in [0, {:g}) mm, the block height", height * 1e3));
  if (job.pile_edge > 0.0 && job.confinement_loads != "permeable-pile-centres")
    throw std::invalid_argument("pile_edge_mm: only with confinement_loads permeable-pile-centres");
  if (!(job.precision.pct >= 0.0) || !std::isfinite(job.precision.pct))
    throw std::invalid_argument("precision_pct: the target must be 0 (off) or positive");
  if (!(job.precision.min_steady_travel > 0.0) || !std::isfinite(job.precision.min_steady_travel))
    throw std::invalid_argument("min_steady_mm: the steady travel before a stop must be positive");
  if (!is_cutter_mud(job.cutter_mud))
    throw std::invalid_argument(std::string("cutter_mud: must be ") + kCutterMudValues);
  for (int n : job.alternate_threads)
    if (n < 1) throw std::invalid_argument("alternate threads: every count must be 1 or more");
  if (job.setup == CutSetup::Slab) {
    if (job.material.dim != 3)
      throw std::invalid_argument(
          "setup: the slab test is a 3D setup (a 2D model is a slab already)");
    for (const CutPass& p : job.passes)
      if (p.y_offset != 0.0)
        throw std::invalid_argument(
            "setup: a slab is as wide as its groove; passes take no lateral offset");
  }
  if ((job.material.dim == 2) != (job.cutter.shape == "polyline2d"))
    throw std::invalid_argument(
        fmt::format("cutter '{}' does not fit a {}D job (2D takes polyline2d)", job.cutter.shape,
                    job.material.dim));
}

namespace {

double nominal_ac(const CutterParams& c, double doc, int dim) {
  if (dim == 2) return doc;  // per metre of thickness
  if (c.shape == "circular") return ac_circular(c.diameter, doc, c.back_rake_deg, c.side_rake_deg);
  return ac_rectangular(c.width, doc, c.side_rake_deg);
}

// Extent along x of the cutter below the rock surface: its front must stay behind the
// block's entry face at the start, and front - back is the engagement distance.
struct XExtent {
  double back = 1e30, front = -1e30;
};
XExtent extent_below_surface(const CutterGeometry& g, double z_surface) {
  XExtent e;
  auto take = [&](const Vec3& v) {
    if (v.z() >= z_surface) return;
    e.back = std::min(e.back, v.x());
    e.front = std::max(e.front, v.x());
  };
  for (const CutterFace& f : g.faces) {
    for (const auto& t : f.triangles)
      for (const Vec3& v : t) take(v);
    for (const auto& sgm : f.segments)
      for (const Vec3& v : sgm) take(v);
  }
  return e;
}

}  // namespace

CutBlock plan_cut_block(const CutJob& job) {
  validate_job(job);
  const FidelityProfile& f = fidelity_profile(job.fidelity);
  const bool k3 = job.material.dim == 3;
  CutBlock b;
  b.material = job.material;
  const double mult = k3 ? f.radius_multiplier_3d : f.radius_multiplier_2d;
  b.material.radius_min *= mult;
  b.material.radius_max *= mult;
  b.length =
      job.block_length > 0.0 ? job.block_length : (k3 ? f.block_length_3d : f.block_length_2d);
  b.height = k3 ? f.block_height_3d : f.block_height_2d;
  b.cut_length = job.cut_length > 0.0 ? job.cut_length : (k3 ? f.cut_length_3d : f.cut_length_2d);
  if (b.cut_length > b.length - 2.0 * b.material.radius_max * 2.0)
    throw std::invalid_argument(fmt::format("cut length {:g} mm does not fit the {:g} mm block",
                                            b.cut_length * 1e3, b.length * 1e3));
  double span = 0.0;
  for (const CutPass& p : job.passes) {
    b.doc_max = std::max(b.doc_max, p.doc);
    if (k3) {
      const CutterGeometry g = place_cutter(job.cutter, p.doc, 0.0, 0.0, 0.0);
      span = std::max(span, groove_width(g, RockProfile::flat(0.0)) + 2.0 * std::abs(p.y_offset));
    }
  }
  // Whole micrometres: the width travels through job files and databases in mm, and a
  // last-digit difference would be another packing.
  const double automatic = job.setup == CutSetup::Slab ? span : 2.5 * span;
  b.width =
      k3 ? std::round((job.block_width > 0.0 ? job.block_width : automatic) * 1e6) / 1e6 : 0.0;
  b.spec.dim = job.material.dim;
  b.spec.box_hi = Vec3(b.length, b.width, b.height);
  b.spec.seed = job.seed;
  if (k3) {
    // Coarser grains with depth (brief section 3); the top zone is deeper than any cut.
    const double top = std::min(b.height * 0.6, std::max(3e-3, b.doc_max + 1.5e-3));
    const double mid = 0.5 * (b.height - top);
    b.spec.zones = {{0.0, mid, 2.0}, {mid, 2.0 * mid, 1.5}, {2.0 * mid, b.height, 1.0}};
  }
  return b;
}

std::string cut_specimen_key(const CutJob& job) {
  const CutBlock b = plan_cut_block(job);
  return hash_key(b.spec.fingerprint(b.material));
}

Specimen cut_specimen(const CutJob& job, bool* was_cached) {
  const CutBlock b = plan_cut_block(job);
  return cached_or_generated(b.material, b.spec, job.threads,
                             job.cache_dir.empty() ? default_specimen_cache_dir() : job.cache_dir,
                             was_cached);
}

namespace {
// One core of the 2-core AMD EPYC development VM, portable build, 2026-12-25, two jobs
// side by side and nothing else running: fitted on the 36 cuts of
// studies/validation-protocol-1-3d{,-standard}.yaml (3 seeds) against the estimated
// particles N and steps n (so the estimates' own bias is absorbed; docs/cutting.md,
// docs/experiments/cost_fit.py). 3D: n (N (a + b ln(N / 600)) + k N^(2/3) under
// pressure): the balls' work, dearer per ball in a bigger block (caches), and the lamp's,
// which follows the block's surface (the pressure cost x1.45 at the quick profile, x1.23
// at the standard). 2D: 16.6 M estimated particle-steps a second over the 24 cuts of
// studies/quickstart.yaml (14-19 M by job, with or without pressure; 2026-12-20).
constexpr double kParticleStepSeconds3d = 4.59e-8, kPerEfoldOfBalls3d = 0.696e-8;
constexpr double kLampSecondsPerStep3d = 1.88e-7;  // x N^(2/3)
constexpr double kParticleStepSeconds2d = 1.0 / 16.6e6;
}  // namespace

CutCost estimate_cut_cost(const CutJob& job) {
  const CutBlock b = plan_cut_block(job);
  const Material& m = b.material;
  const bool k3 = m.dim == 3;
  const double lo = m.radius_min, hi = m.radius_max;
  // Mean grain volume (area in 2D) for radii uniform in [lo, hi] x the zone's multiplier.
  auto grain = [&](double mult) {
    const double a = lo * mult, b = hi * mult;
    return k3 ? std::numbers::pi / 3.0 * (std::pow(b, 4) - std::pow(a, 4)) / (b - a)
              : std::numbers::pi / 3.0 * (std::pow(b, 3) - std::pow(a, 3)) / (b - a);
  };
  const double section = k3 ? b.length * b.width : b.length;
  double grains = 0.0;
  if (b.spec.zones.empty()) grains = section * b.height / grain(1.0);
  for (const SizeZone& z : b.spec.zones)
    grains += section * (z.z_max - z.z_min) / grain(z.radius_multiplier);
  CutCost c;
  c.particles = static_cast<std::size_t>(grains * (1.0 - m.porosity));
  // The automatic step (Simulation::update_timestep) of the smallest grain bonded to
  // its like on every side: contact and bond stiffness of one such pair times the
  // coordination the packings reach (~6.5 in 3D, ~4 in 2D; CostEstimateMatchesTheStep).
  const double mass =
      m.density * (k3 ? 4.0 / 3.0 * std::numbers::pi * lo * lo * lo : std::numbers::pi * lo * lo);
  const double kn = k3 ? 2.0 * lo * m.contact_modulus : m.contact_modulus;
  const double lambda = m.bond_radius_multiplier;
  const double kn_bond =
      k3 ? m.bond_modulus * std::numbers::pi * lambda * lambda * lo / 2.0 : m.bond_modulus * lambda;
  const double coordination = k3 ? 6.5 : 4.0;
  c.dt = 0.8 * std::sqrt(mass / (coordination * (kn + kn_bond)));
  double travel = 0.0, earliest = 0.0;
  for (std::size_t k = 0; k < job.passes.size(); ++k) {
    travel += b.cut_length + 2.0 * hi;
    earliest += std::min(b.cut_length, job.precision.min_steady_travel) + 2.0 * hi;
  }
  // The equilibrium under pressure is a few thousand steps: within the 5 % margin.
  c.steps = static_cast<std::int64_t>(travel / job.velocity / c.dt * 1.05);
  c.particle_steps = static_cast<double>(c.particles) * static_cast<double>(c.steps);
  if (k3) {
    const double balls = std::max(100.0, static_cast<double>(c.particles));
    const double per =
        std::max(0.6 * kParticleStepSeconds3d,
                 kParticleStepSeconds3d + kPerEfoldOfBalls3d * std::log(balls / 600.0));
    const double lamp =
        job.confinement > 0.0 ? kLampSecondsPerStep3d * std::pow(balls, 2.0 / 3.0) : 0.0;
    c.seconds = c.particle_steps * per + static_cast<double>(c.steps) * lamp;
  } else {
    c.seconds = c.particle_steps * kParticleStepSeconds2d;
  }
  c.seconds_earliest =
      job.precision.pct > 0.0 && travel > 0.0 ? c.seconds * earliest / travel : c.seconds;
  return c;
}

namespace {

template <class Dim>
class CutTest {
 public:
  explicit CutTest(const CutJob& job) : job_(job), f_(fidelity_profile(job.fidelity)) {}

  CutResult run() {
    const auto t0 = std::chrono::steady_clock::now();
    validate_job(job_);
    constexpr bool k3 = Dim::kDim == 3;
    const CutBlock block = plan_cut_block(job_);
    const Material& m = block.material;
    length_ = block.length;
    width_ = block.width;
    height_ = block.height;
    surface_ = RockProfile::flat(height_);
    pile_edge_ = effective_pile_edge(job_);
    cut_length_ = block.cut_length;
    min_radius_ = block.material.radius_min;
    const double doc_max = block.doc_max;
    const double kn_grain = Dim::ball_normal_stiffness(m.contact_modulus, m.radius_max);
    if (m.cutter_normal_stiffness < kn_grain)
      spdlog::warn(
          "cutter contact stiffness {:.3g} N/m is below a grain's own {:.3g} N/m (card '{}'): "
          "grains can be pushed through the cutter's faces{}",
          m.cutter_normal_stiffness, kn_grain, m.name,
          k3 ? "" : " (2D stiffnesses are per metre of thickness)");
    const Specimen s = cut_specimen(job_);
    SimulationParams params = simulation_params(m);
    params.threads = job_.threads;
    // Chips fly off at tens of m/s in an atmospheric cut: debris that leaves the scene
    // (the block grown by its own size on every side) is frozen there.
    params.domain_lo = Vec3(0.0, k3 ? 0.0 : -0.5, 0.0);
    params.domain_hi = Vec3(length_, k3 ? width_ : 0.5, height_);
    params.freeze_escaped = true;
    params.count_damping_energy = true;  // the passes' energy budget
    Simulation<Dim> sim(params);
    sim.load_specimen(s);
    add_container(sim, m, doc_max);

    CutResult r;
    r.dim = Dim::kDim;
    r.particles = sim.particles().size();
    r.bonds = sim.bonds().size();
    r.block_length = length_;
    r.block_width = width_;
    r.block_height = height_;
    r.cut_length = cut_length_;
    r.specimen_key = s.key;
    r.fidelity = f_.name;
    r.threads = sim.threads();

    if (job_.confinement > 0.0) {
      if constexpr (k3)
        confinement_ = std::make_unique<ShiningLamp>(job_.confinement, 0.25 * m.radius_min);
      else {
        // Sampled on the card's smallest grain, as the lamp's pixels are: not on the
        // smallest grain still in the body, which changes as grains come off.
        auto chain = std::make_unique<SpanningChain>(job_.confinement, 0.0, length_);
        chain->set_sample_size(SpanningChain::kDefaultSampleFraction * m.radius_min);
        confinement_ = std::move(chain);
      }
    }
    RockProfile rock = RockProfile::flat(height_);
    for (std::size_t k = 0; k < job_.passes.size(); ++k) {
      PassResult pr;
      try {
        pr = run_pass(sim, m, static_cast<int>(k), rock, r);
      } catch (const SimulationError&) {
        // The state that failed, for ParaView: the cutter is the last wall added.
        if (!job_.snapshot_dir.empty())
          write_snapshot(sim, static_cast<int>(sim.walls().walls().size()) - 1, static_cast<int>(k),
                         "_failed");
        throw;
      }
      r.passes.push_back(std::move(pr));
    }
    r.dt = sim.dt();
    r.steps = sim.steps();
    r.balls_escaped = sim.escaped();
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  void add_container(Simulation<Dim>& sim, const Material& m, double doc_max) {
    ContainerSpec c;
    c.dim = Dim::kDim;
    c.setup = job_.setup;
    c.length = length_;
    c.width = width_;
    c.height = height_;
    c.entry_top = height_ - doc_max - 2.0 * m.radius_max;
    c.far_top = height_ + 5e-3;
    c.stiffness = 10.0 * Dim::ball_normal_stiffness(m.contact_modulus, m.radius_max);
    add_cut_container(sim.walls(), c);
  }

  Occluder occluder(const Simulation<Dim>& sim, int wall) const {
    Occluder o;
    for (int fi : sim.walls().walls()[static_cast<std::size_t>(wall)].faces) {
      const WallFace& f = sim.walls().faces()[static_cast<std::size_t>(fi)];
      if (f.kind == FaceKind::Triangle) o.triangles.push_back({f.a, f.b, f.c});
      if (f.kind == FaceKind::Segment) o.segments.push_back({f.a, f.b});
    }
    return o;
  }

  // A grain wholly above the rock surface (by_centre: its centre above it): the debris
  // piled on the face, which the pile's mud options and the pile's sensor act on
  // (docs/cutting-experiments.md, E5-E22, E29). The surface is the rock this pass cuts:
  // over an earlier pass's groove its floor, so that pass's debris left in it is debris
  // too (E35); beyond the cut's end, where no pass went, the block's top.
  bool in_pile(const ParticleArrays& p, std::size_t i, bool by_centre = false) const {
    const Vec3& x = p.x[i];
    const double surface =
        debris_surface_at(surface_, x.x(), Dim::kDim == 3 ? x.y() : 0.0, cut_length_, height_);
    return in_debris_pile(x.z(), p.radius[i], surface, by_centre, pile_edge_);
  }

  void apply_confinement(Simulation<Dim>& sim, int cutter_wall) {
    if (!confinement_) return;
    sim.in_arena([&] { load_confinement(sim, cutter_wall); });  // on the job's threads
  }
  void load_confinement(Simulation<Dim>& sim, int cutter_wall) {
    ParticleArrays& p = sim.particles();
    // "compacted": loose debris (fewer touching neighbours than a grain needs to be held
    // in a packing, 4 in 3D, 3 in 2D) lets the mud through and is neither loaded nor
    // shading; compacted debris on the body is.
    const int min_contacts = job_.confinement_loads == "compacted" ? Dim::kDim + 1 : 0;
    const double gap = job_.debris_contact_gap * min_radius_;
    std::vector<std::uint32_t> fragment =
        sim.fragments(job_.confinement_loads == "bonded", min_contacts, gap);
    // The mud through the pile, to the rock under it: the pile wholly above the initial
    // surface, or (centres) every grain whose centre is above it by more than pile_edge.
    const bool centres = job_.confinement_loads == "permeable-pile-centres";
    if (centres || job_.confinement_loads == "permeable-pile") {
      std::vector<char> pile(p.x.size());
      for (std::size_t i = 0; i < pile.size(); ++i) pile[i] = in_pile(p, i, centres);
      detach_from_fragments(fragment, pile);
    }
    confine_largest_fragment(*confinement_, p.x, p.radius, fragment,
                             cutter_wall >= 0 ? occluder(sim, cutter_wall) : Occluder{}, pressure_);
    if (job_.confinement_loads == "below-surface")  // the pile above the surface: no load
      for (std::size_t i = 0; i < pressure_.size(); ++i)
        if (in_pile(p, i)) pressure_[i].setZero();
    p.external = pressure_;
    mud_ = job_.cutter_mud == "uncovered" && cutter_wall >= 0 ? confinement_->occluder_force()
                                                              : Vec3::Zero();
  }

  int confinement_interval() const { return effective_confinement_interval(job_); }

  // Cycles under the pressure until the block is at rest again.
  std::int64_t equilibrate(Simulation<Dim>& sim, int cutter_wall) {
    if (!confinement_) return 0;
    std::int64_t steps = 0;
    const int every = confinement_interval();
    for (; steps < 40000; steps += every) {
      apply_confinement(sim, cutter_wall);
      sim.run(every);
      if (steps >= 2000 && sim.unbalanced_force_ratio() < 2e-3) break;
    }
    return steps;
  }

  // Chips of an earlier pass can lie where the next cutter appears: they would start
  // deep inside it and fly off at absurd speed. They leave the scene instead.
  static std::size_t clear_debris(Simulation<Dim>& sim, int wall) {
    const WallSet& w = sim.walls();
    std::size_t n = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      for (int fi : w.walls()[static_cast<std::size_t>(wall)].faces)
        if (face_distance(w.faces()[static_cast<std::size_t>(fi)], sim.particles().x[i]).distance <
            sim.particles().radius[i]) {
          sim.freeze_ball(i);
          ++n;
          break;
        }
    return n;
  }

  PassResult run_pass(Simulation<Dim>& sim, const Material& m, int k, RockProfile& rock,
                      CutResult& total) {
    const auto t0 = std::chrono::steady_clock::now();
    surface_ = rock;  // what the earlier passes left (the pile is counted from it)
    PassResult pr;
    const PassStart start = place_pass(m, k, rock, pr);
    const int wall = prepare_pass(sim, m, k, start.g, total);
    const PassRecord rec = cut_pass(sim, m, k, wall, start, pr);
    measure_pass(rec, start.engagement, pr);
    if (!job_.snapshot_dir.empty()) pr.snapshots = write_snapshot(sim, wall, k, "");
    rock = rock.carved_by(start.g);
    pr.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return pr;
  }

  // Where pass k starts (every part below the surface behind the entry face, a grain
  // clear) and what the rock shows its cutter there: the active surface and its split.
  struct PassStart {
    CutterGeometry g;
    double x0 = 0.0;          // the lowest point's start, from the entry face
    double engagement = 0.0;  // the travel until the whole cutter is in the rock
  };
  PassStart place_pass(const Material& m, int k, const RockProfile& rock, PassResult& pr) const {
    const CutPass& pass = job_.passes[static_cast<std::size_t>(k)];
    const double y_centre = Dim::kDim == 3 ? 0.5 * width_ + pass.y_offset : 0.0;
    // Start with every part below the surface behind the entry face, a grain clear.
    CutterGeometry g = place_cutter(job_.cutter, pass.doc, 0.0, y_centre, height_);
    const double x0 = -(extent_below_surface(g, height_).front + 2.0 * m.radius_max);
    g = place_cutter(job_.cutter, pass.doc, x0, y_centre, height_);
    const XExtent placed = extent_below_surface(g, height_);
    const double engagement = placed.front - placed.back;

    pr.pass = k + 1;
    pr.engagement = engagement;
    pr.doc = pass.doc;
    pr.y_offset = pass.y_offset;
    const ActiveSurface as = active_surface(g, rock);
    pr.ac = as.total;
    pr.ac_per_face = as.per_face;
    pr.ac_nominal = nominal_ac(job_.cutter, pass.doc, Dim::kDim);
    if (Dim::kDim == 3 && job_.cutter.shape == "circular" && job_.cutter.edge == "chamfered")
      pr.ac_bookkeeping =
          ac_split_bookkeeping(job_.cutter.diameter, pass.doc, job_.cutter.chamfer_length,
                               job_.cutter.back_rake_deg, job_.cutter.side_rake_deg);
    pr.groove_width = groove_width(g, rock);
    pr.mean_doc = mean_doc(g, rock);
    return {g, x0, engagement};
  }

  // The pass's cutter in the scene, the last pass's debris cleared, and the block in
  // equilibrium under the mud (quasi-static damping); returns the cutter's wall.
  int prepare_pass(Simulation<Dim>& sim, const Material& m, int k, const CutterGeometry& g,
                   CutResult& total) {
    const int wall = add_cutter_wall(sim.walls(), g, fmt::format("cutter-{}", k + 1),
                                     m.cutter_normal_stiffness, m.cutter_kn_ks, m.cutter_friction);
    if (k > 0) total.debris_cleared += clear_debris(sim, wall);
    sim.set_phase(fmt::format("confinement-{}", k + 1));
    const std::size_t cracks_before_conf = sim.cracks().size();
    sim.set_damping(m.local_damping);  // the equilibrium is quasi-static
    total.confinement_steps += equilibrate(sim, wall);
    total.cracks_confinement += sim.cracks().size() - cracks_before_conf;
    return wall;
  }

  // CutJob::alternate_threads: the thread count switched every kThreadSwitchSteps steps
  // of the pass, each count's steps and wall time summed into pr.thread_timing.
  class ThreadAlternation {
   public:
    ThreadAlternation(Simulation<Dim>& sim, const CutJob& job, PassResult& pr)
        : sim_(sim), job_(job), pr_(pr) {
      for (int n : job.alternate_threads) {
        auto same = [n](const ThreadTiming& t) { return t.threads == n; };
        if (std::none_of(pr.thread_timing.begin(), pr.thread_timing.end(), same))
          pr.thread_timing.push_back({n, 0, 0.0});
      }
    }
    void at(std::int64_t step) {
      if (job_.alternate_threads.empty() || step % kThreadSwitchSteps != 0) return;
      if (step > 0) close(step);
      const std::size_t turn =
          static_cast<std::size_t>(step / kThreadSwitchSteps) % job_.alternate_threads.size();
      sim_.set_threads(job_.alternate_threads[turn]);
      start_ = Clock::now();
      start_step_ = step;
    }
    // Closes the last turn and gives the job's own thread count back.
    void finish(std::int64_t steps) {
      if (job_.alternate_threads.empty()) return;
      close(steps);
      sim_.set_threads(job_.threads);
    }

   private:
    using Clock = std::chrono::steady_clock;
    void close(std::int64_t step) {
      for (ThreadTiming& t : pr_.thread_timing)
        if (t.threads == sim_.threads()) {
          t.steps += step - start_step_;
          t.wall_s += std::chrono::duration<double>(Clock::now() - start_).count();
        }
    }
    Simulation<Dim>& sim_;
    const CutJob& job_;
    PassResult& pr_;
    Clock::time_point start_{};
    std::int64_t start_step_ = 0;
  };

  // The signals of a pass, sample by sample (every sample_distance of travel).
  struct PassRecord {
    std::vector<double> xs, ft, fn, fl, ct, cs, steps, rebuilds, dts;
    // The confinement's load on the debris above the original surface (the pile in front
    // of the cutter face): how much of Ft is mud pressure passed on by the pile.
    std::vector<double> pile_fx, pile_fz, pile_balls;
    std::vector<std::string> names;  // the cutter's faces, and the mud where it is a sensor
    std::map<std::string, std::vector<double>> face_f[3];
  };

  // The cutter driven through the block from x0 to the cut's end, sampled; the pass's step,
  // rebuild and crack counts go to pr.
  PassRecord cut_pass(Simulation<Dim>& sim, const Material& m, int k, int wall,
                      const PassStart& start, PassResult& pr) {
    const CutterGeometry& g = start.g;
    const double x0 = start.x0;
    PassRecord rec;
    auto& [xs, ft, fn, fl, ct, cs, steps, rebuilds, dts, pile_fx, pile_fz, pile_balls, names,
           face_f] = rec;
    sim.set_phase(fmt::format("cutting-{}", k + 1));
    sim.set_damping(m.cutting_damping >= 0.0 ? m.cutting_damping : m.local_damping);
    const std::size_t t_before = sim.cracks_of(BondMode::Tension);
    const std::size_t s_before = sim.cracks_of(BondMode::Shear);
    Wall& cutter = sim.walls().walls()[static_cast<std::size_t>(wall)];
    cutter.velocity = Vec3(job_.velocity, 0, 0);
    for (const CutterFace& f : g.faces)
      if (std::find(names.begin(), names.end(), f.name) == names.end()) names.push_back(f.name);
    const bool mud_sensor = confinement_ && job_.cutter_mud != "none";
    if (mud_sensor) names.push_back("mud");  // a sensor of its own
    const double travel = cut_length_ - x0;  // lowest point from x0 to cut_length
    double next_sample = 0.0;
    const int every = confinement_interval();
    const std::int64_t steps0 = sim.steps(), rebuilds0 = sim.rebuilds();
    const double damping0 = sim.damping_energy();
    double work = 0.0, moved_before = cutter.displacement.x();
    ThreadAlternation alternation(sim, job_, pr);
    for (std::int64_t s = 0;; ++s) {
      alternation.at(s);
      if (confinement_ && s % every == 0) apply_confinement(sim, wall);
      sim.step();
      const double moved = sim.walls().walls()[static_cast<std::size_t>(wall)].displacement.x();
      // The faces' force on the rock (minus theirs on the cutter) over the step's advance.
      double fx = 0.0;
      for (int fi : cutter.faces) fx += sim.walls().faces()[static_cast<std::size_t>(fi)].force.x();
      work -= fx * (moved - moved_before);
      moved_before = moved;
      const double x = x0 + moved;  // lowest point, from the block's entry face
      if (moved >= next_sample) {
        next_sample += f_.sample_distance;
        Vec3 sum = Vec3::Zero();
        std::map<std::string, Vec3> per;
        for (int fi : sim.walls().walls()[static_cast<std::size_t>(wall)].faces) {
          const WallFace& face = sim.walls().faces()[static_cast<std::size_t>(fi)];
          // Eigen leaves a default-constructed vector uninitialised: start at zero.
          per.try_emplace(face.name, Vec3::Zero()).first->second += face.force;
          sum += face.force;
        }
        double fx = 0.0, fz = 0.0, pile_n = 0.0;
        {
          const ParticleArrays& pa = sim.particles();
          for (std::size_t i = 0; i < pa.size(); ++i)
            if (in_pile(pa, i)) {
              pile_n += 1.0;
              if (i < pressure_.size()) fx += pressure_[i].x(), fz += pressure_[i].z();
            }
        }
        if (mud_sensor) {
          if (job_.cutter_mud == "pile") mud_ = Vec3(-fx, 0.0, 0.0);
          per["mud"] = mud_;
          sum += mud_;
        }
        xs.push_back(x);
        ft.push_back(-sum.x());
        fn.push_back(sum.z());
        fl.push_back(sum.y());
        ct.push_back(static_cast<double>(sim.cracks_of(BondMode::Tension) - t_before));
        cs.push_back(static_cast<double>(sim.cracks_of(BondMode::Shear) - s_before));
        steps.push_back(static_cast<double>(sim.steps() - steps0));
        rebuilds.push_back(static_cast<double>(sim.rebuilds() - rebuilds0));
        dts.push_back(sim.dt());
        pile_fx.push_back(fx);
        pile_fz.push_back(fz);
        pile_balls.push_back(pile_n);
        for (const std::string& n : names) {
          const Vec3 v = per.count(n) ? per[n] : Vec3::Zero();
          for (int a = 0; a < 3; ++a) face_f[a][n].push_back(v[a]);
        }
        if (job_.on_progress) job_.on_progress(k + 1, moved, travel);
        if (precision_reached(rec, start.engagement, pr)) break;
      }
      if (moved >= travel) break;
    }
    alternation.finish(sim.steps() - steps0);
    pr.cut_to = xs.empty() ? 0.0 : xs.back();
    cutter.velocity.setZero();
    cutter.active = false;  // the next pass brings its own cutter
    pr.steps = sim.steps() - steps0;
    pr.neighbour_rebuilds = sim.rebuilds() - rebuilds0;
    pr.cutter_work = work;
    pr.damping_energy = sim.damping_energy() - damping0;
    pr.cracks_tension = sim.cracks_of(BondMode::Tension) - t_before;
    pr.cracks_shear = sim.cracks_of(BondMode::Shear) - s_before;
    return rec;
  }

  // The forces the metrics read (smoothed_2d_force in 2D, as recorded in 3D).
  std::vector<double> metric_signal(const std::vector<double>& v) const {
    return Dim::kDim == 3 ? v : smoothed_2d_force(v, f_.sample_distance);
  }

  // The samples inside the block (from the entry face on): those the window is taken from.
  static std::size_t first_in_block(const std::vector<double>& xs) {
    return static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), 0.0) - xs.begin());
  }
  static std::vector<double> from(const std::vector<double>& v, std::size_t first) {
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first), v.end());
  }

  // Whether the pass may stop at the sample just recorded: the record so far, read as
  // measure_pass will read it, pins E and M down to the job's target (precision_look:
  // once a millimetre, from where a window of the minimum travel can exist).
  bool precision_reached(const PassRecord& rec, double engagement, PassResult& pr) const {
    const std::optional<StopCheck> c =
        precision_look(rec.xs, rec.ft, rec.fn, rec.xs.size(),
                       {f_.sample_distance, Dim::kDim == 2, engagement}, job_.precision);
    if (!c) return false;
    pr.stop_note = c->why;
    if (c->stop) pr.stopped_by = "precision";
    return c->stop;
  }

  // The metrics over the steady part of the record inside the block, and the signals.
  void measure_pass(const PassRecord& rec, double engagement, PassResult& pr) const {
    const auto& [xs, ft, fn, fl, ct, cs, steps, rebuilds, dts, pile_fx, pile_fz, pile_balls, names,
                 face_f] = rec;
    std::vector<double> cracks(ct.size());
    for (std::size_t i = 0; i < ct.size(); ++i) cracks[i] = ct[i] + cs[i];
    const std::vector<double> fts = metric_signal(ft), fns = metric_signal(fn),
                              fls = metric_signal(fl);
    const std::size_t first = first_in_block(xs);
    auto tail = [first](const std::vector<double>& v) { return from(v, first); };
    const std::vector<double> xin = tail(xs);
    if (xin.size() >= 10) {
      pr.window = steady_state_window(xin, tail(fts), engagement);
      pr.metrics = cut_metrics(xin, tail(fts), tail(fns), tail(fls), tail(cracks), pr.window,
                               pr.ac > 0.0 ? pr.ac : pr.ac_nominal);
      pr.e_nominal = pr.metrics.ft_mean / pr.ac_nominal;
      pr.s_nominal = pr.metrics.fn_mean / pr.ac_nominal;
      pr.cracks_penetration = pr.metrics.cracks_penetration;
      pr.cracks_per_mm = pr.metrics.cracks_per_mm;
    } else {
      pr.window.note = "record too short for a steady state";
    }
    std::vector<double> x_mm = xs;
    for (double& v : x_mm) v *= 1e3;
    pr.signals.columns = {{"x", "mm", x_mm},
                          {"ft", "N", ft},
                          {"fn", "N", fn},
                          {"fl", "N", fl},
                          {"ft_smoothed", "N", fts},
                          {"fn_smoothed", "N", fns},
                          {"cracks_tension", "-", ct},
                          {"cracks_shear", "-", cs},
                          {"steps", "-", steps},
                          {"neighbour_rebuilds", "-", rebuilds},
                          {"dt", "s", dts},
                          {"pile_confinement_fx", "N", pile_fx},
                          {"pile_confinement_fz", "N", pile_fz},
                          {"pile_balls", "-", pile_balls}};
    for (const std::string& n : names) {
      pr.signals.columns.push_back({"fx_" + n, "N", face_f[0].at(n)});
      pr.signals.columns.push_back({"fy_" + n, "N", face_f[1].at(n)});
      pr.signals.columns.push_back({"fz_" + n, "N", face_f[2].at(n)});
    }
    pr.signals.attributes["force_convention"] =
        "ft = -(force on cutter).x, fn = (force on cutter).z, fl = (force on cutter).y";
    pr.signals.attributes["per_unit"] = Dim::kDim == 2 ? "1 m of thickness" : "cutter";
  }

  // The end of pass k (1-based in the names) for ParaView; returns what -> file.
  std::map<std::string, std::string> write_snapshot(const Simulation<Dim>& sim, int wall, int k,
                                                    const std::string& tag) const {
    std::filesystem::create_directories(job_.snapshot_dir);
    std::map<std::string, std::string> files;
    for (const char* what : {"particles", "cracks", "cutter"})
      files[what] = fmt::format("{}/{}_pass{}{}.vtp", job_.snapshot_dir, what, k + 1, tag);
    const ParticleArrays& p = sim.particles();
    ParticleSnapshot snap;
    snap.x = p.x;
    snap.v = p.v;
    snap.radius = p.radius;
    snap.zone = std::vector<int>(p.zone.begin(), p.zone.end());
    snap.damage = damage_per_ball(sim);
    write_particles_vtp(snap, files["particles"]);
    std::vector<CrackLine> lines;
    std::vector<std::uint32_t> slot(p.size());
    for (std::uint32_t i = 0; i < p.size(); ++i) slot[p.id[i]] = i;
    for (const Crack& c : sim.cracks()) {
      const Vec3 d = 0.5 * (p.x[slot[c.j]] - p.x[slot[c.i]]).normalized() * c.radius;
      lines.push_back({c.position - d, c.position + d, static_cast<int>(c.mode), c.time});
    }
    write_cracks_vtp(lines, files["cracks"]);
    std::map<std::string, MeshFace> faces;
    for (int fi : sim.walls().walls()[static_cast<std::size_t>(wall)].faces) {
      const WallFace& f = sim.walls().faces()[static_cast<std::size_t>(fi)];
      MeshFace& mf = faces[f.name];
      if (mf.name.empty()) {
        mf.name = f.name;
        mf.force = Vec3::Zero();
      }
      if (f.kind == FaceKind::Triangle) mf.triangles.push_back({f.a, f.b, f.c});
      if (f.kind == FaceKind::Segment) mf.segments.push_back({f.a, f.b});
      mf.force += f.force;
    }
    std::vector<MeshFace> list;
    for (auto& [n, f] : faces) list.push_back(f);
    write_mesh_vtp(list, files["cutter"]);
    return files;
  }

  CutJob job_;
  const FidelityProfile& f_;
  double length_ = 0, width_ = 0, height_ = 0, cut_length_ = 0;
  double pile_edge_ = 0;                          // effective_pile_edge(job_)
  RockProfile surface_ = RockProfile::flat(0.0);  // the rock the pass cuts (run_pass)
  double min_radius_ = 0;                         // the block's smallest grain
  std::unique_ptr<Confinement> confinement_;
  std::vector<Vec3> pressure_;
  Vec3 mud_ = Vec3::Zero();  // the mud's force on the cutter, from the last evaluation
};

}  // namespace

CutResult run_cut(const CutJob& job) {
  if (job.material.dim == 3) return CutTest<Space3D>(job).run();
  if (job.material.dim == 2) return CutTest<Plane2D>(job).run();
  throw std::invalid_argument("material dimension must be 2 or 3");
}

}  // namespace rockcut
