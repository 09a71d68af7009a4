// The single-cutter cutting test (brief section 5): a rock block in frictionless
// walls, optionally under mud pressure (shining lamp in 3D, spanning chain in 2D),
// cut at constant depth and velocity by a rigid cutter whose faces are force sensors.
// One job may hold several passes on the same block (grooves).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/cutting/active_surface.h"
#include "core/cutting/cut_container.h"
#include "core/cutting/cut_signal.h"
#include "core/cutting/cutter.h"
#include "core/engine/specimen.h"
#include "core/io/table_io.h"
#include "core/rock/material.h"

namespace rockcut {

// Resolution and size of a cut. `thesis` is the reference study's (brief sections 2-5);
// the others trade accuracy for time (docs/cutting.md measures how much).
struct FidelityProfile {
  std::string name;
  std::string description;
  double radius_multiplier_3d = 1.0;  // on the card's grain sizes
  double radius_multiplier_2d = 1.0;
  double block_length_3d = 25e-3, block_height_3d = 8e-3;
  double block_length_2d = 40e-3, block_height_2d = 15e-3;
  double cut_length_3d = 20e-3, cut_length_2d = 25e-3;
  double sample_distance = 0.05e-3;  // m of cutter travel between samples
};
const FidelityProfile& fidelity_profile(const std::string& name);
// What the mud loads unless a job says otherwise (CutJob::confinement_loads), on a card
// without a pile edge.
inline constexpr const char* kDefaultConfinementLoads = "permeable-pile";
// The default on this card: the centres rule where the card carries a pile edge (fitted
// with that rule, rockcut calibrate's `fit: pile_edge`, which refuses any other), else
// kDefaultConfinementLoads. A job naming another rule cuts without the card's edge.
std::string default_confinement_loads(const Material& card);

struct CutJob;
// Steps between two evaluations of the confinement: the job's, or 200 (3D lamp) / 20 (2D chain).
int effective_confinement_interval(const CutJob& job);
std::vector<std::string> fidelity_names();

struct CutPass {
  double doc = 1e-3;      // m
  double y_offset = 0.0;  // lateral offset of the cutter from the block's centre line, m
};

struct CutJob {
  Material material;
  CutterParams cutter;
  std::vector<CutPass> passes{CutPass{}};
  double velocity = 1.0;     // m/s
  double confinement = 0.0;  // mud pressure, Pa
  std::string fidelity = "quick";
  double cut_length = 0.0;    // m; 0 = the profile's
  double block_width = 0.0;   // 3D, m; 0 = 2.5 x the widest groove (slab: the groove)
  double block_length = 0.0;  // m; 0 = the profile's (a longer block for a longer cut)
  CutSetup setup = CutSetup::Block;
  std::uint64_t seed = 1;
  int threads = 0;
  // A timing run, not a physics option: the cutting phase switches between these thread
  // counts every kThreadSwitchSteps steps and times each (PassResult::thread_timing), so
  // that a machine whose speed drifts within minutes slows every count alike. Empty:
  // `threads` throughout.
  std::vector<int> alternate_threads;
  std::string cache_dir;  // specimens; empty = default
  // Steps between re-evaluations of the pressure; 0 = the dimension's default. A load
  // left in place too long on a grain that has lost its support launches it: in 2D the
  // chain puts the pressure of a whole bridged span on its end grains, and at the thesis
  // resolution 200 steps of such a load sent chip grains off at 500 m/s under 40 MPa.
  int confinement_interval = 0;
  // What the mud pressure loads (docs/cutting-experiments.md):
  // - "permeable-pile" (the default since physics 2026.12.22.1, E19-E25): the body and
  //   every grain in contact with it but the debris wholly above the initial surface,
  //   which the mud flows through to the rock under it (neither loaded nor shading);
  // - "permeable-pile-centres": the same with the pile counted by the grain's centre
  //   (above the initial surface plus pile_edge), a boundary that does not rise with the
  //   grain radius as "wholly above" does (E29, E30);
  // - "touching": the body and every grain in contact with it, the pile too (the
  //   pressurised cut then drifts, E5);
  // - "bonded": the body held by intact bonds (broken grains carry none);
  // - "below-surface": touching but not the pile, which still shades the rock under it;
  // - "compacted": touching but not through loose debris (a grain with no intact bond
  //   touching fewer than 4 grains, 3 in 2D: the mud flows through it).
  std::string confinement_loads = kDefaultConfinementLoads;  // is_confinement_loads()
  // "permeable-pile-centres": the height (m) above the initial surface where the pile the
  // mud flows through begins. The debris below it, on the face, stays loaded: a ribbon of
  // a physical thickness, the same at every grain size (docs/cutting-experiments.md, E30).
  // 0: the card's (Material::pile_edge, fitted by rockcut calibrate), itself 0 by default.
  double pile_edge = 0.0;
  // "compacted": neighbours within this fraction of the smallest grain radius count as
  // touching (0: real contacts only; at most the Verlet skin, a quarter of it).
  double debris_contact_gap = 0.0;
  // What of the mud's pressure on the cutter itself counts in its forces
  // (docs/cutting-experiments.md, E3 and E12). A closed body in a uniform pressure feels
  // no net force, so the mud on the cutter's exposed faces pushes it by as much as the mud
  // would push on the faces the rock covers, the other way:
  // - "none": the cutter's forces are its contact forces, as in the study;
  // - "uncovered": the mud on every face the lamp sees as uncovered (x and y;
  //   Confinement::occluder_force); the lamp cannot tell rock touching the face from rock
  //   farther ahead, so it counts too much of the face as covered;
  // - "pile": the mud on the cutter's back behind the debris piled on its face, which
  //   gives back along x the lamp's load on the grains wholly above the initial surface
  //   (the pile's push into the face); nothing shines from below, so z has no share.
  std::string cutter_mud = "none";  // is_cutter_mud() names the three
  // Stop each pass once its steady window pins E and M down to the target (precision_stop,
  // core/cutting/cut_signal.h); pct 0 cuts to the end of the block.
  PrecisionTarget precision;
  std::string snapshot_dir;  // VTK snapshots at the end of each pass when set
  std::function<void(int pass, double done, double total)> on_progress;
};

// Whether `name` is one of CutJob::confinement_loads's values.
bool is_confinement_loads(const std::string& name);
// Whether a grain at height z (centre) and radius r is debris piled above the rock
// surface at `surface` (debris_surface_at): wholly above it, or by_centre, its centre more
// than `edge` above it.
bool in_debris_pile(double z, double radius, double surface, bool by_centre, double edge = 0.0);
// The surface the pile is counted from at a grain's (x, y): the rock the pass cuts, the
// profile the earlier passes left (`rock`: over a groove its floor), up to the cut's end
// (`cut_end`, from the entry face), and beyond it, where no pass went, the block's `top`.
double debris_surface_at(const RockProfile& rock, double x, double y, double cut_end, double top);
// The pile's edge a job cuts with: its own, else its card's, for the centres rule only.
double effective_pile_edge(const CutJob& job);
inline constexpr const char* kConfinementLoadsValues =
    "touching, bonded, below-surface, permeable-pile, permeable-pile-centres or compacted";

// Whether `name` is one of CutJob::cutter_mud's values: none, uncovered or pile.
bool is_cutter_mud(const std::string& name);
inline constexpr const char* kCutterMudValues = "none, uncovered or pile";

// Refuses a job that cannot make sense, naming the parameter (std::invalid_argument).
void validate_job(const CutJob& job);

inline constexpr std::int64_t kThreadSwitchSteps = 1000;

// The cutting steps a pass ran on one thread count, and their wall time (only with
// CutJob::alternate_threads).
struct ThreadTiming {
  int threads = 0;
  std::int64_t steps = 0;
  double wall_s = 0.0;
};

struct PassResult {
  int pass = 0;
  double doc = 0.0, y_offset = 0.0;
  double ac = 0.0;          // geometric, against the rock left by earlier passes, m^2
  double ac_nominal = 0.0;  // the sharp cutter's closed form (the study's E convention)
  std::map<std::string, double> ac_per_face;  // exact projection per face
  AcSplit ac_bookkeeping;  // the study's flat face/chamfer bookkeeping (circular)
  double mean_doc = 0.0, groove_width = 0.0;
  SteadyWindow window;
  // "precision" (the target was reached: precision_stop) or "end of block"; the travel
  // cut, from the entry face; the last check's verdict (why it did not stop sooner).
  std::string stopped_by = "end of block";
  double cut_to = 0.0;      // m
  double engagement = 0.0;  // m of travel until the whole cutter is in the rock
  std::string stop_note;
  CutMetrics metrics{};                              // E and S on the geometric Ac
  double e_nominal = 0.0, s_nominal = 0.0;           // on ac_nominal
  std::size_t cracks_tension = 0, cracks_shear = 0;  // during this pass
  double cracks_penetration = 0.0, cracks_per_mm = 0.0;
  Table signals;                                 // x_mm, ft_n, fn_n, fl_n, per-face forces, cracks
  std::map<std::string, std::string> snapshots;  // particles, cracks, cutter -> VTK file
  std::int64_t steps = 0;
  std::int64_t neighbour_rebuilds = 0;  // what a debris cloud costs: see the signals' column
  // The pass's energy budget, J (J per metre of thickness in 2D), over its whole travel:
  // the work the cutter's faces did on the rock, and what local damping took out of the
  // balls meanwhile (Simulation::damping_energy). Under pressure the mud does work too, so
  // the two are not a closed budget there.
  double cutter_work = 0.0, damping_energy = 0.0;
  double wall_s = 0.0;
  std::vector<ThreadTiming> thread_timing;  // in the order of CutJob::alternate_threads
};

struct CutResult {
  int dim = 3;
  std::vector<PassResult> passes;
  std::size_t particles = 0, bonds = 0;
  double block_length = 0, block_width = 0, block_height = 0;
  double cut_length = 0.0;
  double dt = 0.0;
  std::int64_t steps = 0;
  std::int64_t confinement_steps = 0;
  std::size_t cracks_confinement = 0;
  std::size_t balls_escaped = 0;   // debris frozen after leaving the scene (or cleared)
  std::size_t debris_cleared = 0;  // chips of earlier passes where a later cutter appeared
  double wall_s = 0.0;
  int threads = 0;
  std::string specimen_key;
  std::string fidelity;
};

CutResult run_cut(const CutJob& job);

// The block a job cuts: the card's grains at the profile's size, the block's size and
// the packing that fills it (three size zones in 3D).
struct CutBlock {
  Material material;  // radii scaled by the profile
  SpecimenSpec spec;
  double length = 0.0, width = 0.0, height = 0.0;
  double cut_length = 0.0;
  double doc_max = 0.0;
};
CutBlock plan_cut_block(const CutJob& job);

// The specimen a job cuts, generated once and cached; jobs with the same key share it,
// so a campaign builds each before the jobs that need it.
std::string cut_specimen_key(const CutJob& job);
Specimen cut_specimen(const CutJob& job, bool* was_cached = nullptr);

// An estimate from the block size and the smallest grain's time step, good to a factor
// of about two: enough to schedule the longest jobs first and to plan a study.
struct CutCost {
  std::size_t particles = 0;
  double dt = 0.0;  // estimated automatic time step, s
  std::int64_t steps = 0;
  double particle_steps = 0.0;
  // One core's wall seconds: particle-steps x the cost of one, which grows slowly with
  // the block (caches) and by half under pressure (the lamp, the debris' rebuilds),
  // fitted on the protocol-1 studies at the quick and standard profiles (docs/cutting.md,
  // "What a study costs").
  double seconds = 0.0;
  // With the early stop on (job.precision), the seconds if every pass stopped at the
  // first look it may stop at: once its steady window could span the minimum steady
  // travel. Where a pass really stops between that and the block's end depends on its
  // scatter, which no plan knows; `seconds` counts the whole block. Without the stop,
  // equal to `seconds`.
  double seconds_earliest = 0.0;
};
CutCost estimate_cut_cost(const CutJob& job);

}  // namespace rockcut
