// The DEM engine: balls, linear contacts, parallel bonds and kinematic walls,
// advanced by the PFC cycle (contacts -> force-displacement -> law of motion).
//
// Determinism: every parallel loop writes only its own elements; forces reach the
// balls through a fixed-order gather, never through atomics, so the same inputs
// give bit-identical results on any thread count.
#pragma once

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/engine/bond_lanes.h"
#include "core/engine/contact_linear.h"
#include "core/engine/dimension.h"
#include "core/engine/parallel_bond.h"
#include "core/engine/specimen.h"
#include "core/engine/walls.h"

namespace rockcut {

// A run that went wrong (non-finite values, runaway or lost balls): never garbage.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimulationParams {
  double density = 2650.0;
  double contact_modulus = 4e9;
  double contact_kn_ks = 3.0;
  double friction = 0.5;
  double bond_modulus = 16e9;
  double bond_kn_ks = 4.0;
  double local_damping = 0.7;
  double timestep_safety = 0.8;  // fraction of sqrt(m/k)
  double skin = 0.0;             // Verlet skin, m; 0 = a quarter of the smallest radius
  // A fast ball's lists reach a skin plus this many of its steps of travel further, so
  // that a grain flying through the crushed zone does not renew every list every few
  // dozen steps; 0 = the skin for every ball.
  double mover_lookahead_steps = 400.0;
  Vec3 gravity = Vec3::Zero();
  double max_speed = 500.0;  // m/s; faster balls mean a blow-up
  // Balls outside this box (grown by its own size on each side) are lost.
  Vec3 domain_lo = Vec3::Constant(-1.0);
  Vec3 domain_hi = Vec3::Constant(1.0);
  // What leaving that box means: a failed run (lab tests), or debris that has left the
  // scene (cutting: chips fly off) and is frozen where it is, out of the dynamics.
  bool freeze_escaped = false;
  // Count what local damping takes out of each ball (damping_energy): off unless asked,
  // since the extra store per ball and step costs the kernel a few per cent (the bench).
  bool count_damping_energy = false;
  int threads = 0;  // 0 = all cores
};

// A broken bond.
struct Crack {
  double time = 0.0;
  Vec3 position = Vec3::Zero();  // contact point
  BondMode mode = BondMode::Tension;
  double radius = 0.0;  // bond radius
  int phase = 0;        // index into Simulation::phases()
  std::uint32_t i = 0, j = 0;
};

// A bonded pair: the bond and the linear contact that acts beside it (and alone,
// once the bond has broken, while the balls touch).
struct BondedPair {
  std::uint32_t i = 0, j = 0;
  BondMode mode = BondMode::Intact;
  double radius = 0.0;
  double tensile_strength = 0.0;
  double shear_strength = 0.0;
  BondState state{};
  Vec3 contact_shear = Vec3::Zero();
};

// An unbonded ball-ball pair within the neighbour cut-off.
struct ContactPair {
  std::uint32_t i = 0, j = 0;
  Vec3 shear = Vec3::Zero();
};

struct WallContact {
  std::uint32_t particle = 0;
  int face = 0;
  Vec3 shear = Vec3::Zero();
  Vec3 force = Vec3::Zero();   // on the ball
  Vec3 moment = Vec3::Zero();  // on the ball
  bool touching = false;       // the face of its wall the ball touches (one per wall)
};

struct ParticleArrays {
  std::vector<Vec3> x, v, w;        // position, velocity, angular velocity
  std::vector<Vec3> force, moment;  // last net force and moment, before damping
  std::vector<Vec3> external;       // applied by the caller (confinement), N
  std::vector<double> radius, mass, inv_mass, inv_inertia, kn_ball;
  std::vector<std::int32_t> zone;
  std::vector<std::uint32_t> id;  // index in the specimen as loaded (storage is sorted in space)
  std::vector<char> frozen;       // escaped debris, no longer integrated
  // Energy taken out by local damping on each ball so far (translation and rotation), J
  // (J per metre of thickness in 2D): per ball, so that the sum does not depend on the
  // thread count.
  std::vector<double> damping_work;
  std::size_t size() const { return radius.size(); }
};

struct NeighbourGrid;  // the cells of a neighbour rebuild (simulation.cpp)
struct WallBoxes;      // the bounding boxes of a wall and its faces (simulation.cpp)

template <class Dim>
class Simulation {
 public:
  explicit Simulation(const SimulationParams& p);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  std::uint32_t add_particle(const Vec3& x, double r, int zone = 0);
  // Adds a parallel bond between two balls; returns its index.
  std::size_t add_bond(std::uint32_t i, std::uint32_t j, double radius, double tensile_strength,
                       double shear_strength);
  // Replaces every ball and bond with the specimen's.
  void load_specimen(const Specimen& s);
  // Balls, radii and intact bonds as a specimen (box and metadata are the caller's).
  Specimen to_specimen() const;

  void step();
  void run(std::int64_t steps);

  // Geometry changes invalidate the neighbour lists.
  void set_radius(std::uint32_t i, double r);
  void scale_radii(double factor);
  void remove_particles(const std::vector<char>& remove);  // only before bonds exist
  void request_rebuild() { rebuild_needed_ = true; }

  WallSet& walls() { return walls_; }
  const WallSet& walls() const { return walls_; }
  ParticleArrays& particles() { return p_; }
  const ParticleArrays& particles() const { return p_; }
  const std::vector<BondedPair>& bonds() const {
    sync_bond_state();
    return bonds_;
  }
  const std::vector<ContactPair>& contacts() const { return contacts_; }
  const std::vector<WallContact>& wall_contacts() const { return wall_contacts_; }
  const std::vector<Crack>& cracks() const { return cracks_; }
  const std::vector<std::string>& phases() const { return phases_; }
  SimulationParams& params() { return params_; }
  const SimulationParams& params() const { return params_; }

  // Starts a named phase (seating, loading, cutting...); cracks record it.
  void set_phase(const std::string& name);
  void set_damping(double alpha) { params_.local_damping = alpha; }
  void set_friction(double mu);

  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t rebuilds() const { return rebuilds_; }
  int threads() const { return threads_; }
  // Runs the next steps on n threads (0 = all cores); the numbers do not depend on it.
  void set_threads(int n);
  // Runs f on this simulation's threads: parallel work a caller adds between steps (the
  // confinement's lamp) would otherwise run on every core, whatever `threads` says.
  template <class F>
  void in_arena(F&& f) {
    arena_->execute(std::forward<F>(f));
  }
  std::size_t escaped() const { return escaped_; }
  // Takes a ball out of the simulation where it is (debris in the way of a new cutter).
  void freeze_ball(std::size_t i);

  std::size_t intact_bonds() const;
  // The bonds the step evaluates: the intact ones and the broken ones whose balls may
  // touch before the next rebuild.
  std::size_t bonds_in_lanes() const { return lane_bond_.size(); }
  // The fragment each ball belongs to: balls joined by intact bonds or touching one
  // another (walls join nothing) share a label, the smallest index among them; escaped
  // debris is a fragment of its own.
  // bonded_only: pieces held by intact bonds alone (broken, merely touching grains apart).
  // min_debris_contacts > 0: a grain with no intact bond joins through contacts only when
  // it touches at least that many grains (compacted debris; looser grains stay apart),
  // counting as touching the neighbours within `debris_gap` (m) of it; joins themselves
  // are through real contacts only.
  std::vector<std::uint32_t> fragments(bool bonded_only = false, int min_debris_contacts = 0,
                                       double debris_gap = 0.0) const;
  std::size_t cracks_of(BondMode m) const;
  double kinetic_energy() const;
  double strain_energy() const;
  // What local damping has taken out of the system so far, with count_damping_energy (0
  // without it) (the sum of damping_work, in
  // ball order), J: -sum over steps of the damping force times the ball's velocity at the
  // step's time (the mean of the two half steps'), times dt (integrate says why).
  double damping_energy() const;
  // Mean |net force| over mean |contact force|: the equilibrium measure.
  double unbalanced_force_ratio() const;
  // Average stress (compression positive) of the ball-ball forces over `volume`.
  Eigen::Matrix3d contact_stress(double volume) const;

 private:
  void rebuild_lists();
  void refresh_bond_partners();
  bool build_grid(NeighbourGrid& grid, double& rmax);
  void find_ball_pairs(const NeighbourGrid& grid, double rmax);
  void find_wall_contacts(const std::vector<WallBoxes>& active);
  void add_fast_ball_pairs(const NeighbourGrid& grid, double rmax,
                           std::vector<std::vector<ContactPair>>& found,
                           std::vector<std::uint32_t>& count, std::size_t block);
  void set_move_allowances(const NeighbourGrid& grid, double rmax,
                           const std::vector<WallBoxes>& walls);
  bool bonded(std::uint32_t i, std::uint32_t j) const {
    const auto b0 = bond_partners_.begin() + bond_partner_start_[i];
    const auto b1 = bond_partners_.begin() + bond_partner_start_[i + 1];
    return std::binary_search(b0, b1, j);
  }
  int wall_of(const WallContact& wc) const {
    return walls_.faces()[static_cast<std::size_t>(wc.face)].wall;
  }
  void build_gather();
  void update_timestep();
  void compute_bond_forces();
  void compute_contact_forces();
  void compute_wall_forces();
  void integrate();
  void finish_step();
  BondedPairLaws pair_laws() const;
  LinearContact ball_contact(std::uint32_t i, std::uint32_t j) const;
  ParallelBond bond_law(const BondedPair& b) const;
  // The bonded pairs' state lives in batches of lanes (core/engine/bond_lanes.h) while the
  // run goes on; bonds_ keeps what identifies each pair, its mode, and gets its state
  // back when someone looks. The laws are computed from the radii where they are used.
  void build_bond_blocks();
  void sync_bond_state() const;
  void select_bond_lanes();

  struct PairOutput {
    Vec3 force_j;
    Vec3 moment[2];  // on i, on j
  };
  // A ball's motion in one record, for the bonded lanes' transposing gather
  // (core/engine/lane_transpose.h): x, v and the first two of w in its first 8 doubles.
  struct BallMotion {
    double x[3], v[3], w[3], radius;
  };
  static_assert(sizeof(BallMotion) == 10 * sizeof(double) &&
                    sizeof(PairOutput) == 9 * sizeof(double),
                "the transposing gather and scatter read and write these records as doubles");
  void pack_motion();
  void gather_motion(const BondBlock& blk, PairLanes& lanes) const;
  void put_bond_outputs(const PairLanes& lanes, std::size_t k0, std::size_t real);
  std::vector<BallMotion> motion_;

  SimulationParams params_;
  int threads_ = 1;
  std::unique_ptr<tbb::task_arena> arena_;
  ParticleArrays p_;
  mutable std::vector<BondedPair> bonds_;  // state synced from the blocks on demand
  std::vector<BondBlock> bond_blocks_;
  // The bond in each lane, in bond order: every intact bond, and the broken ones whose
  // balls may touch before the next rebuild (select_bond_lanes).
  std::vector<std::uint32_t> lane_bond_;
  bool bond_blocks_stale_ = true;              // bonds_ changed: rebuild the blocks
  mutable bool bond_state_in_blocks_ = false;  // bonds_'s state is behind the blocks'
  std::vector<ContactPair> contacts_;
  std::vector<WallContact> wall_contacts_;
  WallSet walls_;
  std::vector<Crack> cracks_;
  std::vector<std::string> phases_{"setup"};
  int phase_ = 0;

  // Bonded partners per ball (CSR), to keep bonded pairs out of the contact list.
  std::vector<std::uint32_t> bond_partner_start_, bond_partners_;
  bool bond_partners_dirty_ = true;
  // Fixed-order gather: entries (output index << 1 | side) per ball.
  std::vector<std::uint32_t> gather_start_, gather_entry_;
  std::vector<std::uint32_t> wall_contact_start_;
  std::vector<std::uint32_t> wall_balls_;  // the balls with a wall contact candidate
  std::vector<PairOutput> out_;
  std::vector<Vec3> x_at_build_;
  std::vector<double> move_allowance2_;  // squared, per ball (set_move_allowances)
  // How far beyond the skin each ball's lists reach (0 but for fast balls); a pair is
  // listed within the larger of its two balls' reaches.
  std::vector<double> reach_extra_;
  std::vector<Vec3> wall_disp_at_build_;

  double skin_ = 0.0;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t rebuilds_ = 0;
  std::size_t escaped_ = 0;
  bool rebuild_needed_ = true;
  // Raised by the parallel loops: 1 rebuild due, 2 a bond broke, 4 blow-up.
  std::atomic<unsigned> step_flags_{0};
  std::vector<std::uint32_t> broken_now_;  // the bonds that broke in this step
  std::mutex broken_mutex_;
  std::string blowup_reason_;
};

extern template class Simulation<Space3D>;
extern template class Simulation<Plane2D>;

}  // namespace rockcut
