// Simulation: setting up the balls and bonds, the step and the run, and what is measured
// of the assembly (bonds, fragments, energies, stress). The step's parts are in
// simulation_neighbours.cpp, simulation_forces.cpp, simulation_walls.cpp and
// simulation_motion.cpp, along the PFC cycle.
#include "core/engine/simulation.h"

#include <fmt/format.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <mutex>
#include <numeric>

#include "core/engine/bond_lanes.h"
#include "core/engine/lane_transpose.h"
#include "core/engine/simulation_internal.h"

namespace rockcut {

template <class Dim>
Simulation<Dim>::Simulation(const SimulationParams& p) : params_(p) {
  set_threads(p.threads);
}

template <class Dim>
void Simulation<Dim>::set_threads(int n) {
  const int wanted = n > 0 ? n : tbb::info::default_concurrency();
  if (arena_ && wanted == threads_) return;
  threads_ = wanted;
  params_.threads = n;
  arena_ = std::make_unique<tbb::task_arena>(threads_);
}

template <class Dim>
Simulation<Dim>::~Simulation() = default;

template <class Dim>
std::uint32_t Simulation<Dim>::add_particle(const Vec3& x, double r, int zone) {
  if (!(r > 0.0)) throw std::invalid_argument("ball radius must be positive");
  Vec3 pos = x;
  if constexpr (Dim::kDim == 2) pos.y() = 0.0;
  const double m = Dim::mass(params_.density, r);
  p_.x.push_back(pos);
  p_.v.push_back(Vec3::Zero());
  p_.w.push_back(Vec3::Zero());
  p_.force.push_back(Vec3::Zero());
  p_.moment.push_back(Vec3::Zero());
  p_.external.push_back(Vec3::Zero());
  p_.radius.push_back(r);
  p_.mass.push_back(m);
  p_.inv_mass.push_back(1.0 / m);
  p_.inv_inertia.push_back(1.0 / Dim::moment_of_inertia(m, r));
  p_.kn_ball.push_back(Dim::ball_normal_stiffness(params_.contact_modulus, r));
  p_.zone.push_back(zone);
  p_.id.push_back(static_cast<std::uint32_t>(p_.id.size()));
  p_.frozen.push_back(0);
  p_.damping_work.push_back(0.0);
  bond_partners_dirty_ = true;  // the partner index has one entry per ball
  rebuild_needed_ = true;
  return static_cast<std::uint32_t>(p_.size() - 1);
}

template <class Dim>
BondedPairLaws Simulation<Dim>::pair_laws() const {
  return BondedPairLaws{params_.bond_modulus, params_.bond_kn_ks, params_.contact_modulus,
                        params_.contact_kn_ks, params_.friction};
}

template <class Dim>
LinearContact Simulation<Dim>::ball_contact(std::uint32_t i, std::uint32_t j) const {
  return pair_laws().template contact<Dim>(p_.radius[i], p_.radius[j]);
}

template <class Dim>
ParallelBond Simulation<Dim>::bond_law(const BondedPair& b) const {
  return pair_laws().template bond<Dim>(b.radius, p_.radius[b.i], p_.radius[b.j]);
}

template <class Dim>
std::size_t Simulation<Dim>::add_bond(std::uint32_t i, std::uint32_t j, double radius,
                                      double tensile_strength, double shear_strength) {
  if (i == j || i >= p_.size() || j >= p_.size())
    throw std::invalid_argument(fmt::format("bond between invalid balls {} and {}", i, j));
  sync_bond_state();  // the blocks are rebuilt from bonds_
  BondedPair b;
  b.i = std::min(i, j);
  b.j = std::max(i, j);
  b.radius = radius;
  b.tensile_strength = tensile_strength;
  b.shear_strength = shear_strength;
  bonds_.push_back(b);
  bond_blocks_stale_ = true;
  bond_partners_dirty_ = true;
  rebuild_needed_ = true;
  return bonds_.size() - 1;
}

namespace {

// Spreads the low 10 bits of v so that two zero bits separate each.
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

// Morton (Z-order) permutation of the balls: neighbours in space become
// neighbours in memory, which is what keeps the pair loops in cache.
std::vector<std::uint32_t> spatial_order(const Specimen& s) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  double rmax = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    lo = lo.cwiseMin(s.position[k]);
    hi = hi.cwiseMax(s.position[k]);
    rmax = std::max(rmax, s.radius[k]);
  }
  const double cell = std::max(2.0 * rmax, (hi - lo).maxCoeff() / 1023.0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec3 c = (s.position[k] - lo) / cell;
    keyed[k] = {spread_bits(static_cast<std::uint32_t>(c.x())) |
                    (spread_bits(static_cast<std::uint32_t>(c.y())) << 1) |
                    (spread_bits(static_cast<std::uint32_t>(c.z())) << 2),
                static_cast<std::uint32_t>(k)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) order[k] = keyed[k].second;
  return order;
}

}  // namespace

template <class Dim>
void Simulation<Dim>::load_specimen(const Specimen& s) {
  if (s.dim != Dim::kDim)
    throw std::invalid_argument(
        fmt::format("a {}D specimen cannot be loaded into a {}D run", s.dim, Dim::kDim));
  p_ = ParticleArrays{};
  bonds_.clear();
  bond_state_in_blocks_ = false;
  bond_blocks_stale_ = true;
  contacts_.clear();
  wall_contacts_.clear();
  const std::vector<std::uint32_t> order = spatial_order(s);
  std::vector<std::uint32_t> slot(s.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t src = order[k];
    slot[src] = static_cast<std::uint32_t>(k);
    add_particle(s.position[src], s.radius[src], s.zone[src]);
    p_.id.back() = src;
  }
  std::vector<BondRecord> sorted = s.bonds;
  for (BondRecord& b : sorted) {
    const std::uint32_t i = slot.at(b.i), j = slot.at(b.j);
    b.i = std::min(i, j);
    b.j = std::max(i, j);
  }
  std::sort(sorted.begin(), sorted.end(), [](const BondRecord& a, const BondRecord& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  bonds_.reserve(sorted.size());
  for (const BondRecord& b : sorted)
    add_bond(b.i, b.j, b.radius, b.tensile_strength, b.shear_strength);
}

template <class Dim>
Specimen Simulation<Dim>::to_specimen() const {
  // Back in the order of the ids, so a loaded specimen saves as it came.
  const std::size_t n = p_.size();
  std::vector<std::uint32_t> by_id(n);
  std::iota(by_id.begin(), by_id.end(), 0u);
  std::sort(by_id.begin(), by_id.end(),
            [&](std::uint32_t a, std::uint32_t b) { return p_.id[a] < p_.id[b]; });
  std::vector<std::uint32_t> rank(n);
  for (std::size_t k = 0; k < n; ++k) rank[by_id[k]] = static_cast<std::uint32_t>(k);
  Specimen s;
  s.dim = Dim::kDim;
  for (std::uint32_t k : by_id) {
    s.position.push_back(p_.x[k]);
    s.radius.push_back(p_.radius[k]);
    s.zone.push_back(p_.zone[k]);
  }
  for (const BondedPair& b : bonds_)
    if (b.mode == BondMode::Intact)
      s.bonds.push_back({std::min(rank[b.i], rank[b.j]), std::max(rank[b.i], rank[b.j]), b.radius,
                         b.tensile_strength, b.shear_strength});
  std::sort(s.bonds.begin(), s.bonds.end(), [](const BondRecord& a, const BondRecord& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return s;
}

template <class Dim>
void Simulation<Dim>::set_radius(std::uint32_t i, double r) {
  p_.radius[i] = r;
  p_.mass[i] = Dim::mass(params_.density, r);
  p_.inv_mass[i] = 1.0 / p_.mass[i];
  p_.inv_inertia[i] = 1.0 / Dim::moment_of_inertia(p_.mass[i], r);
  p_.kn_ball[i] = Dim::ball_normal_stiffness(params_.contact_modulus, r);
  rebuild_needed_ = true;
}

template <class Dim>
void Simulation<Dim>::scale_radii(double factor) {
  for (std::uint32_t i = 0; i < p_.size(); ++i) set_radius(i, p_.radius[i] * factor);
}

template <class Dim>
void Simulation<Dim>::remove_particles(const std::vector<char>& remove) {
  if (!bonds_.empty()) throw std::logic_error("remove_particles: bonds already installed");
  ParticleArrays q;
  auto keep = [&](auto& dst, const auto& src) {
    dst.clear();
    for (std::size_t k = 0; k < src.size(); ++k)
      if (!remove[k]) dst.push_back(src[k]);
  };
  keep(q.x, p_.x);
  keep(q.v, p_.v);
  keep(q.w, p_.w);
  keep(q.force, p_.force);
  keep(q.moment, p_.moment);
  keep(q.external, p_.external);
  keep(q.radius, p_.radius);
  keep(q.mass, p_.mass);
  keep(q.inv_mass, p_.inv_mass);
  keep(q.inv_inertia, p_.inv_inertia);
  keep(q.kn_ball, p_.kn_ball);
  keep(q.zone, p_.zone);
  keep(q.id, p_.id);
  keep(q.frozen, p_.frozen);
  keep(q.damping_work, p_.damping_work);
  p_ = std::move(q);
  contacts_.clear();
  wall_contacts_.clear();
  rebuild_needed_ = true;
}

template <class Dim>
void Simulation<Dim>::set_phase(const std::string& name) {
  auto it = std::find(phases_.begin(), phases_.end(), name);
  if (it == phases_.end()) {
    phases_.push_back(name);
    phase_ = static_cast<int>(phases_.size()) - 1;
  } else {
    phase_ = static_cast<int>(it - phases_.begin());
  }
}

template <class Dim>
void Simulation<Dim>::set_friction(double mu) {
  params_.friction = mu;
}

// --- neighbour search -------------------------------------------------------

template <class Dim>
void Simulation<Dim>::step() {
  if (walls_.walls().size() != wall_disp_at_build_.size()) rebuild_needed_ = true;
  if (rebuild_needed_) rebuild_lists();
  arena_->execute([&] {
    pack_motion();
    compute_bond_forces();
    compute_contact_forces();
    compute_wall_forces();
    integrate();
  });
  finish_step();
}

template <class Dim>
void Simulation<Dim>::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

// --- diagnostics --------------------------------------------------------------

template <class Dim>
std::size_t Simulation<Dim>::intact_bonds() const {
  return static_cast<std::size_t>(
      std::count_if(bonds_.begin(), bonds_.end(),
                    [](const BondedPair& b) { return b.mode == BondMode::Intact; }));
}

template <class Dim>
std::vector<std::uint32_t> Simulation<Dim>::fragments(bool bonded_only, int min_debris_contacts,
                                                      double debris_gap) const {
  const std::size_t n = p_.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto join = [&](std::uint32_t i, std::uint32_t j) {
    if (p_.frozen[i] || p_.frozen[j]) return;
    const std::uint32_t a = root(i), b = root(j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  auto touching = [&](std::uint32_t i, std::uint32_t j) {
    const double reach = p_.radius[i] + p_.radius[j];
    return (p_.x[j] - p_.x[i]).squaredNorm() < reach * reach;
  };
  // Grains without an intact bond and with fewer touching neighbours than asked are loose.
  // The pair lists hold every pair within the skin, so a gap up to it is seen.
  auto near = [&](std::uint32_t i, std::uint32_t j) {
    const double reach = p_.radius[i] + p_.radius[j] + debris_gap;
    return (p_.x[j] - p_.x[i]).squaredNorm() < reach * reach;
  };
  std::vector<int> touches;
  std::vector<char> held;
  if (min_debris_contacts > 0) {
    touches.assign(n, 0);
    held.assign(n, 0);
    for (const BondedPair& b : bonds_) {
      if (b.mode == BondMode::Intact) {
        held[b.i] = held[b.j] = 1;
      } else if (near(b.i, b.j)) {
        ++touches[b.i], ++touches[b.j];
      }
    }
    for (const ContactPair& c : contacts_)
      if (near(c.i, c.j)) ++touches[c.i], ++touches[c.j];
  }
  auto loose = [&](std::uint32_t i) {
    return min_debris_contacts > 0 && !held[i] && touches[i] < min_debris_contacts;
  };
  for (const BondedPair& b : bonds_)
    if (b.mode == BondMode::Intact ||
        (!bonded_only && touching(b.i, b.j) && !loose(b.i) && !loose(b.j)))
      join(b.i, b.j);
  if (!bonded_only)
    for (const ContactPair& c : contacts_)
      if (touching(c.i, c.j) && !loose(c.i) && !loose(c.j)) join(c.i, c.j);
  for (std::uint32_t i = 0; i < n; ++i) parent[i] = root(i);
  return parent;
}

template <class Dim>
std::size_t Simulation<Dim>::cracks_of(BondMode m) const {
  return static_cast<std::size_t>(
      std::count_if(cracks_.begin(), cracks_.end(), [m](const Crack& c) { return c.mode == m; }));
}

template <class Dim>
double Simulation<Dim>::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * p_.mass[i] * p_.v[i].squaredNorm() + 0.5 * p_.w[i].squaredNorm() / p_.inv_inertia[i];
  return e;
}

template <class Dim>
double Simulation<Dim>::damping_energy() const {
  double e = 0.0;
  for (double w : p_.damping_work) e += w;
  return e;
}

template <class Dim>
double Simulation<Dim>::strain_energy() const {
  sync_bond_state();
  double e = 0.0;
  for (const BondedPair& b : bonds_) {
    const double overlap = p_.radius[b.i] + p_.radius[b.j] - (p_.x[b.j] - p_.x[b.i]).norm();
    e += ball_contact(b.i, b.j).strain_energy(overlap, b.contact_shear);
    if (b.mode == BondMode::Intact) e += bond_law(b).strain_energy(b.state);
  }
  for (const ContactPair& c : contacts_) {
    const double overlap = p_.radius[c.i] + p_.radius[c.j] - (p_.x[c.j] - p_.x[c.i]).norm();
    e += ball_contact(c.i, c.j).strain_energy(overlap, c.shear);
  }
  for (const WallContact& wc : wall_contacts_) {
    const WallFace& face = walls_.faces()[static_cast<std::size_t>(wc.face)];
    const Wall& w = walls_.walls()[static_cast<std::size_t>(face.wall)];
    const double overlap = p_.radius[wc.particle] - face_distance(face, p_.x[wc.particle]).distance;
    if (wc.touching && overlap > 0.0) {
      const double kn = LinearContact::series(p_.kn_ball[wc.particle], w.normal_stiffness);
      const double ks = LinearContact::series(p_.kn_ball[wc.particle] / params_.contact_kn_ks,
                                              w.normal_stiffness / w.kn_ks);
      e += 0.5 * kn * overlap * overlap + 0.5 * wc.shear.squaredNorm() / ks;
    }
  }
  return e;
}

template <class Dim>
double Simulation<Dim>::unbalanced_force_ratio() const {
  double net = 0.0, contact = 0.0;
  std::size_t nc = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) net += p_.force[i].norm();
  for (std::size_t k = 0; k < out_.size(); ++k) {
    const double f = out_[k].force_j.norm();
    if (f > 0.0) {
      contact += f;
      ++nc;
    }
  }
  for (const WallContact& wc : wall_contacts_) {
    const double f = wc.force.norm();
    if (f > 0.0) {
      contact += f;
      ++nc;
    }
  }
  if (nc == 0 || p_.size() == 0) return 0.0;
  return (net / static_cast<double>(p_.size())) / (contact / static_cast<double>(nc));
}

template <class Dim>
Eigen::Matrix3d Simulation<Dim>::contact_stress(double volume) const {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  const std::size_t nl = lane_bond_.size();
  for (std::size_t k = 0; k < out_.size(); ++k) {
    const std::uint32_t i = k < nl ? bonds_[lane_bond_[k]].i : contacts_[k - nl].i;
    const std::uint32_t j = k < nl ? bonds_[lane_bond_[k]].j : contacts_[k - nl].j;
    s += out_[k].force_j * (p_.x[j] - p_.x[i]).transpose();
  }
  return s / volume;
}

template class Simulation<Space3D>;
template class Simulation<Plane2D>;

}  // namespace rockcut
