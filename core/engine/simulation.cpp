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

namespace rockcut {

namespace {

constexpr unsigned kFlagRebuild = 1u;
constexpr unsigned kFlagBondBroke = 2u;
constexpr unsigned kFlagBlowup = 4u;

template <class F>
void parallel_range(std::size_t n, std::size_t grain, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) f(k);
                    });
}

double sign(double v) { return (v > 0.0) - (v < 0.0); }

// Asks for both cache lines of a record of 65-80 bytes: at the 16-byte alignment of
// vector storage it spans two, those of its first and last bytes.
template <class T>
void prefetch_record(const T* record) {
  static_assert(sizeof(T) > 64 && sizeof(T) <= 80);
  const char* at = reinterpret_cast<const char*>(record);
  __builtin_prefetch(at);
  __builtin_prefetch(at + sizeof(T) - 1);
}

// Local (non-viscous) damping, PFC style: each component loses alpha |F| against
// the direction of motion.
[[gnu::always_inline]] inline Vec3 damped(const Vec3& f, const Vec3& v, double alpha) {
  return Vec3(f.x() - alpha * std::abs(f.x()) * sign(v.x()),
              f.y() - alpha * std::abs(f.y()) * sign(v.y()),
              f.z() - alpha * std::abs(f.z()) * sign(v.z()));
}

}  // namespace

// Bounding boxes of the active walls and of each of their faces (planes are unbounded).
struct FaceBox {
  Vec3 lo, hi;
  bool bounded;
  bool excludes(const Vec3& x, double reach) const {
    return bounded &&
           ((x.array() < lo.array() - reach).any() || (x.array() > hi.array() + reach).any());
  }
};
struct WallBoxes {
  FaceBox box;
  std::vector<std::pair<int, FaceBox>> faces;
};

namespace {

std::vector<WallBoxes> active_wall_boxes(const WallSet& walls) {
  std::vector<WallBoxes> active;
  for (const Wall& w : walls.walls()) {
    if (!w.active || w.faces.empty()) continue;
    WallBoxes wf;
    wf.box = {Vec3::Constant(std::numeric_limits<double>::max()),
              Vec3::Constant(-std::numeric_limits<double>::max()), true};
    for (int fi : w.faces) {
      const WallFace& f = walls.faces()[static_cast<std::size_t>(fi)];
      FaceBox b{f.a, f.a, f.kind != FaceKind::Plane};
      if (f.kind != FaceKind::Plane) {
        b.lo = b.lo.cwiseMin(f.b);
        b.hi = b.hi.cwiseMax(f.b);
      }
      if (f.kind == FaceKind::Triangle) {
        b.lo = b.lo.cwiseMin(f.c);
        b.hi = b.hi.cwiseMax(f.c);
      }
      wf.box.bounded = wf.box.bounded && b.bounded;
      wf.box.lo = wf.box.lo.cwiseMin(b.lo);
      wf.box.hi = wf.box.hi.cwiseMax(b.hi);
      wf.faces.emplace_back(fi, b);
    }
    active.push_back(std::move(wf));
  }
  return active;
}

// Whether a face is a ball's wall candidate: within its radius + skin (a plane also
// from behind, down to that depth).
bool wall_candidate(const WallFace& f, const FaceDistance& d, double reach) {
  return d.distance < reach && !(f.kind == FaceKind::Plane && d.distance < -reach);
}

}  // namespace

// The cells of a neighbour rebuild: half the largest cut-off wide at least, balls
// listed cell by cell.
struct NeighbourGrid {
  Vec3 lo = Vec3::Zero();
  int dims[3] = {1, 1, 1};
  double inv[3] = {1.0, 1.0, 1.0}, width[3] = {1.0, 1.0, 1.0};
  std::vector<std::uint32_t> cell_start, cell_balls;
  // Centre and radius of each of cell_balls, in the same order: a scan reads its
  // cells' balls as one run of memory.
  struct Ball {
    double x, y, z, r;
  };
  std::vector<Ball> balls;
  std::vector<double> cell_rmax;  // the largest ball of each cell
  std::vector<double> near_rmax;  // the largest ball within two cells of each cell

  // near_rmax from cell_rmax: a 5-wide running maximum along each axis in turn.
  void find_near_rmax() {
    near_rmax = cell_rmax;
    for (int a = 0; a < 3; ++a) {
      if (dims[a] == 1) continue;
      const std::vector<double> in = near_rmax;
      const std::size_t stride = a == 0 ? 1 : a == 1 ? dims[0] : std::size_t(dims[0]) * dims[1];
      for (int z = 0; z < dims[2]; ++z)
        for (int y = 0; y < dims[1]; ++y)
          for (int x = 0; x < dims[0]; ++x) {
            const int at = a == 0 ? x : a == 1 ? y : z;
            const std::size_t c = index(x, y, z);
            double m = 0.0;
            for (int d = std::max(0, at - 2) - at; d <= std::min(dims[a] - 1, at + 2) - at; ++d)
              m = std::max(m,
                           in[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) +
                                                       d * static_cast<std::ptrdiff_t>(stride))]);
            near_rmax[c] = m;
          }
    }
  }

  int cell_of(const Vec3& x, int a) const { return cell_at(x[a], a); }
  std::size_t cell_index_of(const Vec3& x) const {
    return index(cell_of(x, 0), cell_of(x, 1), cell_of(x, 2));
  }
  int cell_at(double coordinate, int a) const {
    // Clamped before the conversion: a flat extent makes inv huge, and a double beyond
    // int's range has no int value.
    const double c = (coordinate - lo[a]) * inv[a];
    return c <= 0.0 ? 0 : c >= dims[a] - 1 ? dims[a] - 1 : static_cast<int>(c);
  }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims[1] + y) * dims[0] + x;
  }
  // Gap from x to cell c along axis a (0 inside it).
  double gap(const Vec3& x, int a, int c) const {
    const double c_lo = lo[a] + c * width[a];
    return std::max({0.0, c_lo - x[a], x[a] - (c_lo + width[a])});
  }
  // How far from x a ball's centre can be and still lie outside the cells within
  // `depth` of x's: the distance to the nearest cell beyond them (no balls lie off the
  // grid).
  double scanned_reach(const Vec3& x, int depth = 2) const {
    double reach = std::numeric_limits<double>::max();
    for (int a = 0; a < 3; ++a) {
      const int c = cell_of(x, a);
      if (c - depth > 0) reach = std::min(reach, x[a] - (lo[a] + (c - depth) * width[a]));
      if (c + depth < dims[a] - 1)
        reach = std::min(reach, lo[a] + (c + depth + 1) * width[a] - x[a]);
    }
    return reach;
  }
  // visit(c, g2) for each cell within `depth` of x's own along every axis whose squared
  // gap g2 to x is below reach squared.
  template <class Visit>
  void for_cells_near(const Vec3& x, double reach, Visit&& visit, int depth = 2) const {
    const double reach2 = reach * reach * (1.0 + 1e-9);
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      const int c = cell_of(x, a);
      from[a] = std::max(c - depth, cell_at(x[a] - reach, a));
      to[a] = std::min(c + depth, cell_at(x[a] + reach, a));
    }
    for (int z = from[2]; z <= to[2]; ++z) {
      const double gz = gap(x, 2, z);
      if (gz * gz >= reach2) continue;
      for (int y = from[1]; y <= to[1]; ++y) {
        const double gy = gap(x, 1, y);
        const double gzy2 = gz * gz + gy * gy;
        if (gzy2 >= reach2) continue;
        for (int xc = from[0]; xc <= to[0]; ++xc) {
          const double gx = gap(x, 0, xc);
          const double g2 = gzy2 + gx * gx;
          if (g2 < reach2) visit(index(xc, y, z), g2);
        }
      }
    }
  }
};

template <class Dim>
Simulation<Dim>::Simulation(const SimulationParams& p) : params_(p) {
  threads_ = p.threads > 0 ? p.threads : tbb::info::default_concurrency();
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
void Simulation<Dim>::build_bond_blocks() {
  const std::size_t nl = lane_bond_.size();
  bond_blocks_.assign((nl + kBondBatch - 1) / kBondBatch, BondBlock{});
  // Laid out anew each time a broken pair comes back (select_bond_lanes): in parallel.
  arena_->execute([&] {
    parallel_range(bond_blocks_.size(), 64, [&](std::size_t blk) {
      BondBlock& out = bond_blocks_[blk];
      for (std::size_t l = 0; l < kBondBatch; ++l) {
        const std::size_t s = blk * kBondBatch + l;
        const BondedPair& b = bonds_[lane_bond_[std::min(s, nl - 1)]];
        const bool real = s < nl;
        out.i[l] = b.i;
        out.j[l] = b.j;
        const BondState st = real ? b.state : BondState{};
        out.normal_force[l] = st.normal_force;
        out.twist[l] = st.twist;
        set_lane(out.shear_force, l, st.shear_force);
        set_lane(out.bending, l, st.bending);
        set_lane(out.contact_shear, l, real ? b.contact_shear : Vec3::Zero());
        out.bond_radius[l] = b.radius;
        out.tensile_strength[l] = b.tensile_strength;
        out.shear_strength[l] = b.shear_strength;
        out.intact[l] = real && b.mode == BondMode::Intact ? 1 : 0;
      }
    });
  });
  bond_blocks_stale_ = false;
  bond_state_in_blocks_ = false;
}

template <class Dim>
void Simulation<Dim>::sync_bond_state() const {
  if (!bond_state_in_blocks_) return;
  arena_->execute([&] {
    parallel_range(lane_bond_.size(), 1024, [&](std::size_t s) {
      const BondBlock& blk = bond_blocks_[s / kBondBatch];
      const std::size_t l = s % kBondBatch;
      BondedPair& b = bonds_[lane_bond_[s]];
      b.state.normal_force = blk.normal_force[l];
      b.state.twist = blk.twist[l];
      b.state.shear_force = to_vec3(blk.shear_force, l);
      b.state.bending = to_vec3(blk.bending, l);
      b.contact_shear = to_vec3(blk.contact_shear, l);
    });
  });
  bond_state_in_blocks_ = false;
}

// A quarter of a thesis cut's bonds break, and most of their balls part: such a pair
// gives exactly nothing (no bond, no contact, a shear history reset out of contact), yet
// costs the lanes as much as an intact one. A broken bond stays in the lanes while its
// balls may touch before the next rebuild, each ball moving at most its allowance; the
// rest are dropped, and taken back once they may touch again. Dropping only zeros
// changes no sum. The lanes are laid out anew when a pair must come back, or when the
// dropped ones are worth it.
template <class Dim>
void Simulation<Dim>::select_bond_lanes() {
  std::vector<std::uint32_t> want;
  want.reserve(lane_bond_.size());
  bool comes_back = false;
  std::size_t droppable = 0;
  std::size_t lane = 0;  // lane_bond_ is in bond order: walked beside k
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const BondedPair& b = bonds_[k];
    const bool in_lanes = lane < lane_bond_.size() && lane_bond_[lane] == k;
    if (in_lanes) ++lane;
    bool keep = b.mode == BondMode::Intact;
    if (!keep) {
      // Dropped a skin beyond what is needed, so that a pair at the edge does not come
      // and go at every rebuild.
      const double reach = (p_.radius[b.i] + p_.radius[b.j] + std::sqrt(move_allowance2_[b.i]) +
                            std::sqrt(move_allowance2_[b.j])) *
                           (1.0 + 1e-6);
      const double d2 = (p_.x[b.j] - p_.x[b.i]).squaredNorm();
      const bool must = d2 <= reach * reach;
      keep = must || (in_lanes && d2 <= (reach + skin_) * (reach + skin_));
      if (must && !in_lanes) comes_back = true;
    }
    if (keep) want.push_back(static_cast<std::uint32_t>(k));
    if (!keep && in_lanes) ++droppable;
  }
  if (!comes_back && (droppable == 0 || droppable * 16 < lane_bond_.size())) return;
  sync_bond_state();
  lane_bond_ = std::move(want);
  build_bond_blocks();
}

template <class Dim>
void Simulation<Dim>::rebuild_lists() {
  const std::size_t n = p_.size();
  ++rebuilds_;
  if (bond_blocks_stale_) {
    lane_bond_.resize(bonds_.size());
    std::iota(lane_bond_.begin(), lane_bond_.end(), 0u);
    build_bond_blocks();
  }
  if (bond_partners_dirty_ || bond_partner_start_.size() != n + 1) {
    std::vector<std::uint32_t> count(n + 1, 0);
    for (const BondedPair& b : bonds_) {
      ++count[b.i + 1];
      ++count[b.j + 1];
    }
    std::partial_sum(count.begin(), count.end(), count.begin());
    bond_partner_start_ = count;
    bond_partners_.assign(bonds_.size() * 2, 0);
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (const BondedPair& b : bonds_) {
      bond_partners_[fill[b.i]++] = b.j;
      bond_partners_[fill[b.j]++] = b.i;
    }
    for (std::size_t i = 0; i < n; ++i)
      std::sort(bond_partners_.begin() + bond_partner_start_[i],
                bond_partners_.begin() + bond_partner_start_[i + 1]);
    bond_partners_dirty_ = false;
  }

  double rmin = std::numeric_limits<double>::max(), rmax = 0.0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    rmin = std::min(rmin, p_.radius[i]);
    rmax = std::max(rmax, p_.radius[i]);
    if (p_.frozen[i]) continue;  // escaped debris takes no part in contacts
    lo = lo.cwiseMin(p_.x[i]);
    hi = hi.cwiseMax(p_.x[i]);
  }
  if (!(lo.x() <= hi.x())) lo = hi = Vec3::Zero();
  if (n == 0) {
    contacts_.clear();
    wall_contacts_.clear();
    wall_contact_start_.assign(1, 0);
    wall_balls_.clear();
    build_gather();
    return;
  }
  skin_ = params_.skin > 0.0 ? params_.skin : 0.25 * rmin;
  // Cells half the largest cut-off, scanned two deep, and only those whose gap to this
  // ball is below its radius + the cell's largest radius + skin: a fine ball among
  // fine ones scans a fraction of what 27 cells sized by the coarse zone cover.
  const double cell = 0.5 * (2.0 * rmax + skin_);
  NeighbourGrid grid;
  grid.lo = lo;
  int* dims = grid.dims;
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    // floor, not floor + 1: every cell must be at least half the largest cut-off wide,
    // or a pair within it can sit three cells apart and be missed.
    dims[a] = std::max(1, static_cast<int>(std::min(extent / cell, 2000.0)));
  }
  if constexpr (Dim::kDim == 2) dims[1] = 1;
  // Cap the grid for scattered balls; blow-up detection catches the runaways.
  while (static_cast<double>(dims[0]) * dims[1] * dims[2] > 8.0 * static_cast<double>(n) + 64)
    for (int a = 0; a < 3; ++a) dims[a] = std::max(1, dims[a] / 2);
  for (int a = 0; a < 3; ++a) {
    grid.inv[a] = dims[a] / (hi[a] - lo[a] + 1e-300);
    grid.width[a] = 1.0 / grid.inv[a];
  }
  const std::size_t ncells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  grid.cell_start.assign(ncells + 1, 0);
  grid.cell_balls.resize(n);
  std::vector<std::uint32_t> cell_index(n);
  constexpr std::uint32_t kNoCell = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.frozen[i]) {
      cell_index[i] = kNoCell;
      continue;
    }
    const Vec3& x = p_.x[i];
    const std::size_t c = grid.cell_index_of(x);
    cell_index[i] = static_cast<std::uint32_t>(c);
    ++grid.cell_start[c + 1];
  }
  std::partial_sum(grid.cell_start.begin(), grid.cell_start.end(), grid.cell_start.begin());
  grid.cell_rmax.assign(ncells, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (cell_index[i] != kNoCell)
      grid.cell_rmax[cell_index[i]] = std::max(grid.cell_rmax[cell_index[i]], p_.radius[i]);
  {
    std::vector<std::uint32_t> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (cell_index[i] != kNoCell)
        grid.cell_balls[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
  }
  grid.find_near_rmax();
  grid.balls.resize(grid.cell_start[ncells]);
  for (std::size_t k = 0; k < grid.balls.size(); ++k) {
    const std::uint32_t j = grid.cell_balls[k];
    grid.balls[k] = {p_.x[j].x(), p_.x[j].y(), p_.x[j].z(), p_.radius[j]};
  }

  // Scan the neighbour cells of ball i; j > i only, bonded pairs excluded. Raw
  // pointers, so that emitting a pair does not make the compiler reload them.
  const std::uint32_t* cell_balls = grid.cell_balls.data();
  const NeighbourGrid::Ball* cell_ball = grid.balls.data();
  const std::uint32_t* cell_start = grid.cell_start.data();
  const double* cell_rmax = grid.cell_rmax.data();
  auto for_neighbours = [&](std::uint32_t i, auto&& emit) {
    if (p_.frozen[i]) return;
    const Vec3 xi = p_.x[i];
    const double ri = p_.radius[i], skin = skin_;
    // Every partner lies within two cells, so no farther than the largest ball there.
    const std::size_t own = grid.cell_index_of(xi);
    grid.for_cells_near(xi, ri + grid.near_rmax[own] + skin, [&](std::size_t c, double g2) {
      const double cell_reach = ri + cell_rmax[c] + skin;
      if (g2 >= cell_reach * cell_reach * (1.0 + 1e-9)) return;
      // A cell lists its balls in index order: those after i are a suffix.
      const std::uint32_t end = cell_start[c + 1];
      for (std::uint32_t k = static_cast<std::uint32_t>(
               std::upper_bound(cell_balls + cell_start[c], cell_balls + end, i) - cell_balls);
           k < end; ++k) {
        const NeighbourGrid::Ball& b = cell_ball[k];
        const double cut = ri + b.r + skin;
        if ((Vec3(b.x, b.y, b.z) - xi).squaredNorm() >= cut * cut) continue;
        const std::uint32_t j = cell_balls[k];
        if (!bonded(i, j)) emit(j);
      }
    });
  };

  // One scan: each fixed block of balls collects its pairs, then they are laid out
  // in ball order, sorted by partner, with the shear history carried over.
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<ContactPair>> found(blocks);
  std::vector<std::uint32_t> count(n + 1, 0);
  arena_->execute([&] {
    parallel_range(blocks, 1, [&](std::size_t b) {
      std::vector<ContactPair>& out = found[b];
      for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
        const std::size_t first = out.size();
        for_neighbours(static_cast<std::uint32_t>(i), [&](std::uint32_t j) {
          out.push_back(ContactPair{static_cast<std::uint32_t>(i), j, Vec3::Zero()});
        });
        count[i + 1] = static_cast<std::uint32_t>(out.size() - first);
      }
    });
  });
  add_fast_ball_pairs(grid, rmax, found, count, kBlock);
  std::partial_sum(count.begin(), count.end(), count.begin());

  // Old contacts by first ball, to carry their shear history over.
  std::vector<ContactPair> old = std::move(contacts_);
  std::vector<std::uint32_t> old_start(n + 1, 0);
  for (const ContactPair& c : old)
    if (c.i < n) ++old_start[c.i + 1];
  std::partial_sum(old_start.begin(), old_start.end(), old_start.begin());

  contacts_.assign(count[n], ContactPair{});
  arena_->execute([&] {
    parallel_range(blocks, 1, [&](std::size_t b) {
      const std::size_t i0 = b * kBlock, i1 = std::min(n, (b + 1) * kBlock);
      std::copy(found[b].begin(), found[b].end(), contacts_.begin() + count[i0]);
      for (std::size_t i = i0; i < i1; ++i) {
        const auto first = contacts_.begin() + count[i], last = contacts_.begin() + count[i + 1];
        std::sort(first, last,
                  [](const ContactPair& a, const ContactPair& c) { return a.j < c.j; });
        std::uint32_t o = old_start[i];
        for (auto it = first; it != last; ++it) {
          while (o < old_start[i + 1] && old[o].j < it->j) ++o;
          if (o < old_start[i + 1] && old[o].j == it->j) it->shear = old[o].shear;
        }
      }
    });
  });

  const std::vector<WallBoxes> wall_boxes = active_wall_boxes(walls_);
  find_wall_contacts(wall_boxes);

  x_at_build_ = p_.x;
  wall_disp_at_build_.clear();
  for (const Wall& w : walls_.walls()) wall_disp_at_build_.push_back(w.displacement);
  update_timestep();
  set_move_allowances(grid, rmax, wall_boxes);
  select_bond_lanes();
  build_gather();
  rebuild_needed_ = false;
}

// A ball that would travel a quarter skin in mover_lookahead_steps steps has its lists
// reach further: one more skin plus that travel, as far as the cells it scans allow. It
// then may move that much further before it asks for a rebuild; in a cut, one grain
// thrown off the cutter at 10-50 m/s otherwise renewed every list every 50 steps. The
// pairs beyond the skin join the blocks of the scan above (the larger reach of the two
// balls lists a pair; the ball of that reach finds it, once). They are candidates, not
// stiffness: update_timestep counts the pairs within the skin only, as before.
// Cells a fast ball scans out from its own: two more than every ball, for room to reach.
constexpr int kFastBallDepth = 4;

template <class Dim>
void Simulation<Dim>::add_fast_ball_pairs(const NeighbourGrid& grid, double rmax,
                                          std::vector<std::vector<ContactPair>>& found,
                                          std::vector<std::uint32_t>& count, std::size_t block) {
  const std::size_t n = p_.size();
  reach_extra_.assign(n, 0.0);
  const double lookahead = params_.mover_lookahead_steps * dt_;
  if (!(lookahead > 0.0)) return;
  std::vector<std::uint32_t> fast;
  for (std::size_t i = 0; i < n; ++i) {
    const double travel = p_.v[i].norm() * lookahead;
    if (p_.frozen[i] || !(travel > 0.25 * skin_)) continue;
    // Pairs out to this reach all lie in the cells its scan visits.
    const double room = grid.scanned_reach(p_.x[i], kFastBallDepth) - p_.radius[i] - rmax - skin_;
    reach_extra_[i] = std::max(0.0, std::min(skin_ + travel, room));
    if (reach_extra_[i] > 0.0) fast.push_back(static_cast<std::uint32_t>(i));
  }
  if (fast.empty()) return;
  std::vector<std::vector<ContactPair>> beyond(fast.size());
  arena_->execute([&] {
    parallel_range(fast.size(), 4, [&](std::size_t k) {
      const std::uint32_t i = fast[k];
      const Vec3 xi = p_.x[i];
      const double ri = p_.radius[i], ei = reach_extra_[i];
      grid.for_cells_near(
          xi, ri + rmax + skin_ + ei,
          [&](std::size_t c, double g2) {
            const double cell_reach = ri + grid.cell_rmax[c] + skin_ + ei;
            if (g2 >= cell_reach * cell_reach * (1.0 + 1e-9)) return;
            for (std::uint32_t e = grid.cell_start[c]; e < grid.cell_start[c + 1]; ++e) {
              const std::uint32_t j = grid.cell_balls[e];
              const double ej = reach_extra_[j];
              if (j == i || ej > ei || (ej == ei && j < i)) continue;  // j's own scan lists it
              const NeighbourGrid::Ball& b = grid.balls[e];
              const double cut = ri + b.r + skin_, reach = cut + ei;
              const double d2 = (Vec3(b.x, b.y, b.z) - xi).squaredNorm();
              if (d2 < cut * cut || d2 >= reach * reach || bonded(i, j)) continue;
              beyond[k].push_back(ContactPair{std::min(i, j), std::max(i, j), Vec3::Zero()});
            }
          },
          kFastBallDepth);
    });
  });
  std::vector<ContactPair> extra;
  for (const auto& v : beyond) extra.insert(extra.end(), v.begin(), v.end());
  std::sort(extra.begin(), extra.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  // Each block's pairs stay in ball order: merged, a ball's pairs beyond its skin after
  // the others (the layout sorts each ball's pairs by partner).
  for (auto at = extra.begin(); at != extra.end();) {
    const std::size_t b = at->i / block;
    const auto end =
        std::find_if(at, extra.end(), [&](const ContactPair& c) { return c.i / block != b; });
    std::vector<ContactPair> merged;
    merged.reserve(found[b].size() + static_cast<std::size_t>(end - at));
    std::merge(found[b].begin(), found[b].end(), at, end, std::back_inserter(merged),
               [](const ContactPair& x, const ContactPair& y) { return x.i < y.i; });
    found[b] = std::move(merged);
    for (; at != end; ++at) ++count[at->i + 1];
  }
}

// Ball-wall candidates within the skin, with their shear history carried over by
// (ball, face). A box around each triangle or segment, and one around each wall made
// of them, lets almost every ball skip a cutter mesh with a few comparisons: the
// closest-point search over every face was most of a rebuild while cutting.
template <class Dim>
void Simulation<Dim>::find_wall_contacts(const std::vector<WallBoxes>& active) {
  const std::size_t n = p_.size();
  const auto& faces = walls_.faces();
  auto for_candidates = [&](std::uint32_t i, auto&& emit) {
    if (p_.frozen[i]) return;
    const Vec3& x = p_.x[i];
    const double reach = p_.radius[i] + skin_ + reach_extra_[i];
    for (const WallBoxes& w : active) {
      if (w.box.excludes(x, reach)) continue;
      for (const auto& [fi, box] : w.faces) {
        if (box.excludes(x, reach)) continue;
        const WallFace& f = faces[static_cast<std::size_t>(fi)];
        if (wall_candidate(f, face_distance(f, x), reach)) emit(fi);
      }
    }
  };

  std::vector<WallContact> old = std::move(wall_contacts_);
  std::vector<std::uint32_t> old_start(n + 1, 0);
  for (const WallContact& wc : old)
    if (wc.particle < n) ++old_start[wc.particle + 1];
  std::partial_sum(old_start.begin(), old_start.end(), old_start.begin());
  std::vector<std::uint32_t> count(n + 1, 0);
  arena_->execute([&] {
    parallel_range(n, 256, [&](std::size_t i) {
      std::uint32_t c = 0;
      for_candidates(static_cast<std::uint32_t>(i), [&](int) { ++c; });
      count[i + 1] = c;
    });
  });
  std::partial_sum(count.begin(), count.end(), count.begin());
  wall_contacts_.assign(count[n], WallContact{});
  arena_->execute([&] {
    parallel_range(n, 256, [&](std::size_t i) {
      std::uint32_t k = count[i];
      for_candidates(static_cast<std::uint32_t>(i), [&](int fi) {
        WallContact& wc = wall_contacts_[k++];
        wc.particle = static_cast<std::uint32_t>(i);
        wc.face = fi;
        for (std::uint32_t o = old_start[i]; o < old_start[i + 1]; ++o)
          if (old[o].face == fi) {
            wc.shear = old[o].shear;
            wc.touching = old[o].touching;
          }
      });
    });
  });
  wall_contact_start_ = std::move(count);
  wall_balls_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (wall_contact_start_[i + 1] > wall_contact_start_[i])
      wall_balls_.push_back(static_cast<std::uint32_t>(i));
}

// Between rebuilds a ball may move half the skin: any pair left off the lists is at
// least a skin apart. A fast ball with room around it (a grain thrown off the crushed
// zone) may move half its real clearance c instead: two balls moving c_i / 2 and c_j / 2
// close a gap of at least max(c_i, c_j) by less than that, and so do a ball and a wall
// that moves at most half a skin. Grains in free flight asked for a full rebuild every
// ~15 steps of a thesis cut before.
template <class Dim>
void Simulation<Dim>::set_move_allowances(const NeighbourGrid& grid, double rmax,
                                          const std::vector<WallBoxes>& walls) {
  const std::size_t n = p_.size();
  move_allowance2_.assign(n, 0.25 * skin_ * skin_);
  // Only a ball that would use up the skin within this many steps is worth the search.
  constexpr double kSteps = 100.0;
  const double fast = 0.5 * skin_ / (kSteps * dt_);
  std::vector<std::uint32_t> movers;
  for (std::size_t i = 0; i < n; ++i)
    if (!p_.frozen[i] && (p_.v[i].squaredNorm() > fast * fast || reach_extra_[i] > 0.0))
      movers.push_back(static_cast<std::uint32_t>(i));
  if (movers.empty()) return;
  // Fast balls look as deep as their lists may reach (add_fast_ball_pairs).
  const int depth = params_.mover_lookahead_steps > 0.0 ? kFastBallDepth : 2;
  arena_->execute([&] {
    parallel_range(movers.size(), 8, [&](std::size_t k) {
      const std::uint32_t i = movers[k];
      const Vec3& xi = p_.x[i];
      const double ri = p_.radius[i];
      // Balls beyond the cells scanned are at least this far.
      double clear = grid.scanned_reach(xi, depth) - ri - rmax;
      const double rnear = depth == 2 ? grid.near_rmax[grid.cell_index_of(xi)] : rmax;
      grid.for_cells_near(
          xi, ri + clear + rnear,
          [&](std::size_t c, double g2) {
            if (std::sqrt(g2) - ri - grid.cell_rmax[c] >= clear) return;
            for (std::uint32_t e = grid.cell_start[c]; e < grid.cell_start[c + 1]; ++e) {
              const std::uint32_t j = grid.cell_balls[e];
              if (j == i || bonded(i, j)) continue;
              const NeighbourGrid::Ball& b = grid.balls[e];
              const double cut = ri + b.r + skin_ + std::max(reach_extra_[i], reach_extra_[j]);
              const double d2 = (Vec3(b.x, b.y, b.z) - xi).squaredNorm();
              if (d2 < cut * cut) continue;  // on the list
              clear = std::min(clear, std::sqrt(d2) - ri - b.r);
            }
          },
          depth);
      for (const WallBoxes& w : walls) {
        if (w.box.excludes(xi, ri + clear)) continue;
        for (const auto& [fi, box] : w.faces) {
          if (box.excludes(xi, ri + clear)) continue;
          const WallFace& f = walls_.faces()[static_cast<std::size_t>(fi)];
          const FaceDistance d = face_distance(f, xi);
          if (wall_candidate(f, d, ri + skin_ + reach_extra_[i])) continue;
          clear = std::min(clear, std::abs(d.distance) - ri);
        }
      }
      clear = std::max(clear, skin_);  // what every gap off the lists is at least
      move_allowance2_[i] = 0.25 * clear * clear;
    });
  });
}

template <class Dim>
void Simulation<Dim>::build_gather() {
  const std::size_t n = p_.size();
  const std::size_t nl = lane_bond_.size();
  out_.assign(nl + contacts_.size(), PairOutput{Vec3::Zero(), {Vec3::Zero(), Vec3::Zero()}});
  gather_start_.assign(n + 1, 0);
  for (const std::uint32_t k : lane_bond_) {
    ++gather_start_[bonds_[k].i + 1];
    ++gather_start_[bonds_[k].j + 1];
  }
  for (const ContactPair& c : contacts_) {
    ++gather_start_[c.i + 1];
    ++gather_start_[c.j + 1];
  }
  std::partial_sum(gather_start_.begin(), gather_start_.end(), gather_start_.begin());
  gather_entry_.assign(gather_start_[n], 0);
  std::vector<std::uint32_t> fill(gather_start_.begin(), gather_start_.end() - 1);
  for (std::size_t s = 0; s < nl; ++s) {
    const BondedPair& b = bonds_[lane_bond_[s]];
    gather_entry_[fill[b.i]++] = static_cast<std::uint32_t>(s << 1);
    gather_entry_[fill[b.j]++] = static_cast<std::uint32_t>((s << 1) | 1u);
  }
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const std::size_t idx = nl + k;
    gather_entry_[fill[contacts_[k].i]++] = static_cast<std::uint32_t>(idx << 1);
    gather_entry_[fill[contacts_[k].j]++] = static_cast<std::uint32_t>((idx << 1) | 1u);
  }
}

// dt = safety * min sqrt(m / sum k) over balls, translational and rotational. Every
// pair within the cut-off counts, touching or not, so that contacts forming before
// the next rebuild cannot make the step unstable.
template <class Dim>
void Simulation<Dim>::update_timestep() {
  const std::size_t n = p_.size();
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  for (const BondedPair& b : bonds_) {
    const bool intact = b.mode == BondMode::Intact;
    const ParallelBond law = bond_law(b);
    const LinearContact contact = ball_contact(b.i, b.j);
    const double k = contact.kn + (intact ? law.kn_area : 0.0);
    const double r = contact.ks + (intact ? law.ks_area : 0.0);
    // Each pair counts with its stiffest direction, as kn (not kn + ks) does for the
    // translation: a bond bends about the axes across its normal and twists about the
    // normal, so it stiffens any one axis of rotation by the larger of the two only.
    const double rot = intact ? std::max(law.kn_inertia, law.ks_polar) : 0.0;
    kt[b.i] += k;
    kt[b.j] += k;
    kr[b.i] += r * p_.radius[b.i] * p_.radius[b.i] + rot;
    kr[b.j] += r * p_.radius[b.j] * p_.radius[b.j] + rot;
  }
  for (const ContactPair& c : contacts_) {
    // A fast ball's pairs beyond the skin (add_fast_ball_pairs) are no nearer contact
    // than the pairs never listed: they do not stiffen it. Only a fast ball has them.
    if (reach_extra_[c.i] > 0.0 || reach_extra_[c.j] > 0.0) {
      const double cut = p_.radius[c.i] + p_.radius[c.j] + skin_;
      if ((x_at_build_[c.j] - x_at_build_[c.i]).squaredNorm() >= cut * cut) continue;
    }
    const LinearContact contact = ball_contact(c.i, c.j);
    kt[c.i] += contact.kn;
    kt[c.j] += contact.kn;
    kr[c.i] += contact.ks * p_.radius[c.i] * p_.radius[c.i];
    kr[c.j] += contact.ks * p_.radius[c.j] * p_.radius[c.j];
  }
  // One contact per ball and wall, however many of its faces are near.
  bool counted = false;  // this run of one ball's faces on one wall
  for (std::size_t e = 0; e < wall_contacts_.size(); ++e) {
    const WallContact& wc = wall_contacts_[e];
    const int wall = wall_of(wc);
    if (e == 0 || wall_contacts_[e - 1].particle != wc.particle ||
        wall_of(wall_contacts_[e - 1]) != wall)
      counted = false;
    if (counted) continue;
    if (reach_extra_[wc.particle] > 0.0) {  // as for the ball pairs: within the skin only
      const WallFace& f = walls_.faces()[static_cast<std::size_t>(wc.face)];
      const double reach = p_.radius[wc.particle] + skin_;
      if (!wall_candidate(f, face_distance(f, x_at_build_[wc.particle]), reach)) continue;
    }
    counted = true;
    const Wall& w = walls_.walls()[static_cast<std::size_t>(wall)];
    const double kn = LinearContact::series(p_.kn_ball[wc.particle], w.normal_stiffness);
    kt[wc.particle] += kn;
    kr[wc.particle] += kn / w.kn_ks * p_.radius[wc.particle] * p_.radius[wc.particle];
  }
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (kt[i] > 0.0) best = std::min(best, std::sqrt(p_.mass[i] / kt[i]));
    if (kr[i] > 0.0) best = std::min(best, std::sqrt(1.0 / (p_.inv_inertia[i] * kr[i])));
  }
  if (best == std::numeric_limits<double>::max()) {
    // No neighbours at all: use a lone ball against one stiff partner.
    for (std::size_t i = 0; i < n; ++i)
      best = std::min(best, std::sqrt(p_.mass[i] / p_.kn_ball[i]));
  }
  if (n > 0) dt_ = params_.timestep_safety * best;
}

// --- forces -------------------------------------------------------------------

template <class Dim>
void Simulation<Dim>::pack_motion() {
  motion_.resize(p_.size());
  parallel_range(p_.size(), 2048, [&](std::size_t i) {
    const Vec3 &x = p_.x[i], &v = p_.v[i], &w = p_.w[i];
    motion_[i] = BallMotion{
        {x.x(), x.y(), x.z()}, {v.x(), v.y(), v.z()}, {w.x(), w.y(), w.z()}, p_.radius[i]};
  });
}

static_assert(kBondBatch % 8 == 0, "the lanes move in groups of eight");

template <class Dim>
void Simulation<Dim>::gather_motion(const BondBlock& blk, PairLanes& lanes) const {
  for (std::size_t l0 = 0; l0 < kBondBatch; l0 += 8) {
    const double* at_i[8];
    const double* at_j[8];
    for (std::size_t k = 0; k < 8; ++k) {
      at_i[k] = reinterpret_cast<const double*>(&motion_[blk.i[l0 + k]]);
      at_j[k] = reinterpret_cast<const double*>(&motion_[blk.j[l0 + k]]);
    }
    transpose8x8(at_i, {&lanes.xi[0][l0], &lanes.xi[1][l0], &lanes.xi[2][l0], &lanes.vi[0][l0],
                        &lanes.vi[1][l0], &lanes.vi[2][l0], &lanes.wi[0][l0], &lanes.wi[1][l0]});
    transpose8x8(at_j, {&lanes.xj[0][l0], &lanes.xj[1][l0], &lanes.xj[2][l0], &lanes.vj[0][l0],
                        &lanes.vj[1][l0], &lanes.vj[2][l0], &lanes.wj[0][l0], &lanes.wj[1][l0]});
    for (std::size_t k = 0; k < 8; ++k) {
      const BallMotion& a = motion_[blk.i[l0 + k]];
      const BallMotion& b = motion_[blk.j[l0 + k]];
      lanes.wi[2][l0 + k] = a.w[2];
      lanes.wj[2][l0 + k] = b.w[2];
      lanes.ri[l0 + k] = a.radius;
      lanes.rj[l0 + k] = b.radius;
    }
  }
}

template <class Dim>
void Simulation<Dim>::put_bond_outputs(const PairLanes& lanes, std::size_t k0, std::size_t real) {
  std::size_t l0 = 0;
  for (; l0 + 8 <= real; l0 += 8) {
    double* rows[8];
    for (std::size_t k = 0; k < 8; ++k) rows[k] = reinterpret_cast<double*>(&out_[k0 + l0 + k]);
    transpose8x8({&lanes.force[0][l0], &lanes.force[1][l0], &lanes.force[2][l0],
                  &lanes.moment_i[0][l0], &lanes.moment_i[1][l0], &lanes.moment_i[2][l0],
                  &lanes.moment_j[0][l0], &lanes.moment_j[1][l0]},
                 rows);
    for (std::size_t k = 0; k < 8; ++k) out_[k0 + l0 + k].moment[1].z() = lanes.moment_j[2][l0 + k];
  }
  for (std::size_t l = l0; l < real; ++l)  // the last bonds, fewer than eight
    out_[k0 + l] = PairOutput{to_vec3(lanes.force, l),
                              {to_vec3(lanes.moment_i, l), to_vec3(lanes.moment_j, l)}};
}

template <class Dim>
void Simulation<Dim>::compute_bond_forces() {
  const double dt = dt_;
  const BondedPairLaws laws = pair_laws();
  const std::size_t nl = lane_bond_.size();
  parallel_range(bond_blocks_.size(), 32, [&](std::size_t batch) {
    BondBlock& blk = bond_blocks_[batch];
    // The blocks stream from memory in batch order, but a 2 kB record read in sixteen
    // places is not a stream the hardware prefetcher follows.
    if (batch + 2 < bond_blocks_.size()) {
      const char* ahead = reinterpret_cast<const char*>(&bond_blocks_[batch + 2]);
      for (std::size_t at = 0; at < sizeof(BondBlock); at += 64) __builtin_prefetch(ahead + at, 1);
    }
    PairLanes lanes;
    gather_motion(blk, lanes);
    // The next batch's balls, while this one's laws run (its indices came in with the
    // prefetch above).
    if (batch + 1 < bond_blocks_.size()) {
      const BondBlock& next = bond_blocks_[batch + 1];
      for (std::size_t l = 0; l < kBondBatch; ++l) {
        prefetch_record(&motion_[next.i[l]]);
        prefetch_record(&motion_[next.j[l]]);
      }
    }
    evaluate_bond_lanes<Dim>(blk, lanes, dt, laws);
    const std::size_t k0 = batch * kBondBatch;
    const std::size_t real = std::min(kBondBatch, nl - k0);
    for (std::size_t l = 0; l < real; ++l) {
      if (lanes.failed[l] != 0) {
        const std::uint32_t k = lane_bond_[k0 + l];
        bonds_[k].mode = static_cast<BondMode>(lanes.failed[l]);
        step_flags_.fetch_or(kFlagBondBroke, std::memory_order_relaxed);
        const std::lock_guard<std::mutex> lock(broken_mutex_);  // a few bonds a step at most
        broken_now_.push_back(k);
      }
    }
    put_bond_outputs(lanes, k0, real);
  });
  bond_state_in_blocks_ = true;
}

template <class Dim>
void Simulation<Dim>::compute_contact_forces() {
  const double dt = dt_;
  const std::size_t nl = lane_bond_.size();
  const BondedPairLaws laws = pair_laws();
  parallel_range(contacts_.size(), 1024, [&](std::size_t k) {
    ContactPair& c = contacts_[k];
    // A ball's motion in one record: two cache lines, where x, v, w and r are four.
    const BallMotion &a = motion_[c.i], &b = motion_[c.j];
    const Vec3 xi(a.x), xj(b.x);
    const Vec3 d = xj - xi;
    const double reach = a.radius + b.radius;
    if (d.squaredNorm() >= reach * reach) {
      c.shear.setZero();
      out_[nl + k] = PairOutput{Vec3::Zero(), {Vec3::Zero(), Vec3::Zero()}};
      return;
    }
    const PairKinematics kin =
        pair_kinematics(xi, xj, a.radius, b.radius, Vec3(a.v), Vec3(b.v), Vec3(a.w), Vec3(b.w), dt);
    double fn;
    const Vec3 f = laws.contact<Dim>(a.radius, b.radius).evaluate(kin, dt, c.shear, fn);
    const Vec3 nxf = kin.normal.cross(f);
    out_[nl + k] = PairOutput{f, {-kin.arm_i * nxf, -kin.arm_j * nxf}};
  });
}

// A wall is a convex body, so a ball touches it at one point: that of its nearest face
// (ties to the first). Faces side by side all reach a ball near their shared edge or
// vertex, and each counting its own overlap multiplied the force there (a grain at
// the centre of a cutter's 96-triangle face got 96 contacts). The shear spring stays
// with the ball and wall when the nearest face changes: sliding across a facet edge is
// not a new contact.
template <class Dim>
void Simulation<Dim>::compute_wall_forces() {
  const double dt = dt_;
  const auto& faces = walls_.faces();
  const auto& walls = walls_.walls();
  // Most balls are far from every wall: only those with a candidate face are visited.
  parallel_range(wall_balls_.size(), 64, [&](std::size_t e) {
    const std::uint32_t i = wall_balls_[e];
    const std::uint32_t end = wall_contact_start_[i + 1];
    for (std::uint32_t g0 = wall_contact_start_[i], g1; g0 < end; g0 = g1) {
      const int wall_index = wall_of(wall_contacts_[g0]);
      g1 = g0 + 1;
      while (g1 < end && wall_of(wall_contacts_[g1]) == wall_index) ++g1;
      const Wall& wall = walls[static_cast<std::size_t>(wall_index)];
      std::uint32_t nearest = end;
      FaceDistance d;
      Vec3 shear = Vec3::Zero();
      for (std::uint32_t e = g0; e < g1; ++e) {
        WallContact& wc = wall_contacts_[e];
        if (wc.touching) shear = wc.shear;
        wc.touching = false;
        wc.shear.setZero();
        wc.force.setZero();
        wc.moment.setZero();
        if (!wall.active) continue;
        const WallFace& face = faces[static_cast<std::size_t>(wc.face)];
        // A ball farther from a triangle's plane than its radius cannot touch the
        // triangle: most of a cutter mesh's candidates end here, before the closest point.
        if (face.kind == FaceKind::Triangle &&
            std::abs((p_.x[i] - face.a).dot(face.normal)) > p_.radius[i])
          continue;
        const FaceDistance fd = face_distance(face, p_.x[i]);
        if (fd.distance < p_.radius[i] && (nearest == end || fd.distance < d.distance)) {
          nearest = e;
          d = fd;
        }
      }
      if (nearest == end) continue;
      WallContact& wc = wall_contacts_[nearest];
      const double overlap = p_.radius[i] - d.distance;
      const double kn = LinearContact::series(p_.kn_ball[i], wall.normal_stiffness);
      const double ks = LinearContact::series(p_.kn_ball[i] / params_.contact_kn_ks,
                                              wall.normal_stiffness / wall.kn_ks);
      const double mu = std::min(params_.friction, wall.friction);
      const Vec3& n = d.normal;  // from the face to the ball
      const Vec3 arm = -(p_.radius[i] - 0.5 * overlap) * n;
      const Vec3 v = p_.v[i] + p_.w[i].cross(arm) - wall.velocity;
      const Vec3 vs = v - v.dot(n) * n;
      rotate_into_plane(shear, n, p_.w[i] * dt);
      shear -= ks * dt * vs;
      const double fn = kn * overlap;
      const double s2 = shear.squaredNorm();
      if (s2 > mu * mu * fn * fn) shear *= mu * fn / std::sqrt(s2);
      wc.touching = true;
      wc.shear = shear;
      wc.force = fn * n + shear;
      wc.moment = arm.cross(wc.force);
    }
  });
}

template <class Dim>
void Simulation<Dim>::integrate() {
  const double dt = dt_;
  const double alpha = params_.local_damping;
  const Vec3 g = params_.gravity;
  const double vmax2 = params_.max_speed * params_.max_speed;
  const Vec3 span = params_.domain_hi - params_.domain_lo;
  const Vec3 dom_lo = params_.domain_lo - span, dom_hi = params_.domain_hi + span;
  parallel_range(p_.size(), 512, [&](std::size_t i) {
    Vec3 f = p_.external[i] + p_.mass[i] * g;
    Vec3 m = Vec3::Zero();
    for (std::uint32_t e = gather_start_[i]; e < gather_start_[i + 1]; ++e) {
      // Branch-free: which side a ball is on follows no pattern a predictor learns.
      // sign * force is exactly +-force, so the sums are those of f += / f -=.
      const std::uint32_t code = gather_entry_[e];
      const std::uint32_t side = code & 1u;
      const PairOutput& o = out_[code >> 1];
      const double sign = static_cast<double>(2 * static_cast<int>(side) - 1);
      f += sign * o.force_j;
      m += o.moment[side];
    }
    for (std::uint32_t e = wall_contact_start_[i]; e < wall_contact_start_[i + 1]; ++e) {
      f += wall_contacts_[e].force;
      m += wall_contacts_[e].moment;
    }
    Dim::project_translation(f);
    Dim::project_rotation(m);
    p_.force[i] = f;
    p_.moment[i] = m;
    if (p_.frozen[i]) return;
    p_.v[i] += damped(f, p_.v[i], alpha) * (p_.inv_mass[i] * dt);
    p_.w[i] += damped(m, p_.w[i], alpha) * (p_.inv_inertia[i] * dt);
    p_.x[i] += p_.v[i] * dt;
    const Vec3& x = p_.x[i];
    const double v2 = p_.v[i].squaredNorm();
    // (frozen balls returned above)
    if (!(v2 <= vmax2) || !std::isfinite(x.sum()) || (x.array() < dom_lo.array()).any() ||
        (x.array() > dom_hi.array()).any())
      step_flags_.fetch_or(kFlagBlowup, std::memory_order_relaxed);
    if ((x - x_at_build_[i]).squaredNorm() > move_allowance2_[i])
      step_flags_.fetch_or(kFlagRebuild, std::memory_order_relaxed);
  });
}

template <class Dim>
void Simulation<Dim>::freeze_ball(std::size_t i) {
  if (p_.frozen.at(i)) return;
  p_.frozen[i] = 1;
  p_.v[i].setZero();
  p_.w[i].setZero();
  ++escaped_;
  rebuild_needed_ = true;
}

template <class Dim>
void Simulation<Dim>::finish_step() {
  unsigned flags = step_flags_.exchange(0);
  if ((flags & kFlagBlowup) && params_.freeze_escaped) {
    // Debris beyond the scene stops there; anything else is a real blow-up.
    const Vec3 span = params_.domain_hi - params_.domain_lo;
    bool other = false;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (p_.frozen[i]) continue;
      const Vec3& x = p_.x[i];
      const bool finite = std::isfinite(x.sum()) && std::isfinite(p_.v[i].sum());
      const bool outside = (x.array() < (params_.domain_lo - span).array()).any() ||
                           (x.array() > (params_.domain_hi + span).array()).any();
      if (finite && outside && p_.v[i].norm() <= params_.max_speed) {
        p_.frozen[i] = 1;
        p_.v[i].setZero();
        p_.w[i].setZero();
        ++escaped_;
        rebuild_needed_ = true;  // out of every contact list
      } else if (!finite || p_.v[i].norm() > params_.max_speed) {
        other = true;
      }
    }
    if (!other) flags &= ~kFlagBlowup;
  }
  if (flags & kFlagBlowup) {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Vec3& x = p_.x[i];
      if (!std::isfinite(x.sum()) || !std::isfinite(p_.v[i].sum()))
        throw SimulationError(fmt::format(
            "blow-up at step {} (t = {:.6g} s): ball {} has a non-finite position or velocity",
            steps_, time_, i));
      if (p_.v[i].norm() > params_.max_speed)
        throw SimulationError(
            fmt::format("blow-up at step {} (t = {:.6g} s): ball {} (radius {:.3g} mm, at ({:.4g}, "
                        "{:.4g}, {:.4g}) mm) "
                        "moves at {:.3g} m/s (limit {:.3g} m/s)",
                        steps_, time_, i, p_.radius[i] * 1e3, x.x() * 1e3, x.y() * 1e3, x.z() * 1e3,
                        p_.v[i].norm(), params_.max_speed));
    }
    const Vec3 span = params_.domain_hi - params_.domain_lo;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Vec3& x = p_.x[i];
      if ((x.array() < (params_.domain_lo - span).array()).any() ||
          (x.array() > (params_.domain_hi + span).array()).any())
        throw SimulationError(fmt::format(
            "lost balls at step {} (t = {:.6g} s): ball {} at ({:.4g}, {:.4g}, {:.4g}) mm, moving "
            "at {:.3g} m/s, left the domain far behind the walls",
            steps_, time_, p_.id[i], x.x() * 1e3, x.y() * 1e3, x.z() * 1e3, p_.v[i].norm()));
    }
    throw SimulationError(fmt::format("lost balls at step {} (t = {:.6g} s)", steps_, time_));
  }
  if (flags & kFlagBondBroke) {
    // In bond order, whichever thread saw a bond break first. A bond breaks once: its
    // lane is not intact after.
    std::sort(broken_now_.begin(), broken_now_.end());
    for (const std::uint32_t k : broken_now_) {
      const BondedPair& b = bonds_[k];
      const Vec3 d = p_.x[b.j] - p_.x[b.i];
      const double dist = d.norm();
      const double overlap = p_.radius[b.i] + p_.radius[b.j] - dist;
      Crack c;
      c.time = time_;
      c.position = p_.x[b.i] + (p_.radius[b.i] - 0.5 * overlap) * d / dist;
      c.mode = b.mode;
      c.radius = b.radius;
      c.phase = phase_;
      c.i = p_.id[b.i];
      c.j = p_.id[b.j];
      cracks_.push_back(c);
    }
    broken_now_.clear();
  }
  if (flags & kFlagRebuild) rebuild_needed_ = true;
  const auto& walls = walls_.walls();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].velocity.squaredNorm() > 0.0)
      walls_.translate(static_cast<int>(w), walls[w].velocity * dt_);
    if (w < wall_disp_at_build_.size() &&
        (walls[w].displacement - wall_disp_at_build_[w]).squaredNorm() > 0.25 * skin_ * skin_)
      rebuild_needed_ = true;
  }
  for (WallFace& f : walls_.faces()) f.force.setZero();
  for (const WallContact& wc : wall_contacts_) walls_.faces()[wc.face].force -= wc.force;
  time_ += dt_;
  ++steps_;
}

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
