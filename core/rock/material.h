// Material card: the micro-properties of a bonded-particle rock (brief section 2).
// Cards are YAML files in materials/ written in engineering units (mm, GPa, MPa);
// the struct holds SI units (m, Pa, kg/m^3) so the engine never converts.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

namespace rockcut {

// What to do with a negative strength drawn from N(mean, std): the study is silent.
enum class NegativeDrawRule { Resample, Clamp };

struct StrengthDistribution {
  double mean = 0.0;  // Pa
  double std = 0.0;   // Pa
};

// The packing's seating stress unless a card sets one (Pa): a small stress, so that the
// bonds lock in little (PFC's material genesis, brief section 3).
inline constexpr double kDefaultSeatingStress = 1.0e6;

struct Material {
  std::string name;
  int dim = 3;  // 2 (disks, plane strain, thickness 1 m) or 3 (spheres)

  // Grains
  double density = 2650.0;         // kg/m^3
  double radius_min = 0.1e-3;      // m
  double radius_max = 0.3e-3;      // m (uniform radius distribution in [min, max])
  double contact_modulus = 4.0e9;  // Ec, Pa (PFC 4.0 definition)
  double contact_kn_ks = 3.0;      // kn/ks
  double friction = 4.0;           // ball friction coefficient mu

  // Cement (parallel bonds)
  double bond_radius_multiplier = 1.0;                // lambda
  double bond_modulus = 16.0e9;                       // Eb, Pa
  double bond_kn_ks = 4.0;                            // kn_b/ks_b
  StrengthDistribution bond_tensile{25.0e6, 70.0e6};  // sigma_c
  StrengthDistribution bond_shear{130.0e6, 60.0e6};   // tau_c
  NegativeDrawRule negative_draw = NegativeDrawRule::Resample;

  // Packing
  double porosity = 0.20;              // target of radius expansion
  double bond_gap_tolerance = 1.0e-6;  // m: pairs closer than this are bonded
  // Isotropic stress the packing is brought to before bonding (Pa, at the packing's own
  // contact modulus): higher means denser, with the overlaps locked in by the bonds.
  double seating_stress = kDefaultSeatingStress;
  double local_damping = 0.7;  // alpha, every phase unless set below
  // Local damping of the cutting phase (a dynamic cut, not a quasi-static test); < 0:
  // local_damping. PFC's 0.7 is a quasi-static choice (docs/cutting-experiments.md).
  double cutting_damping = -1.0;

  // Cutter-rock contact (not given by the study: it sets the face friction angle)
  // N/m per contact; in 2D per metre of thickness, like the ball stiffness 2 t Ec,
  // so a 2D card needs a value ~10^3 times the 3D one (default_cutter_normal_stiffness).
  double cutter_normal_stiffness = 1.0e8;
  double cutter_kn_ks = 1.0;
  double cutter_friction = 0.4;
  // Height (m) above the initial surface up to which the mud keeps loading the debris on
  // the cutter face, for confinement_loads permeable-pile-centres when the job sets none
  // (CutJob::pile_edge). Not given by the study: fitted like the friction
  // (rockcut calibrate, `fit: pile_edge`; docs/cutting-experiments.md, E30-E32). 0: none.
  double pile_edge = 0.0;

  // Free-form provenance (calibration targets, achieved values, source).
  std::map<std::string, std::string> provenance;
};

// A bad card: the message names the file, the key and the line.
class MaterialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads and validates a card. `name_or_path` is either a path to a YAML file or the
// name of a card shipped in materials/ (e.g. "vosges-3d"), searched for in
// `materials_dir` (defaults to the source tree's materials/ folder).
// Several times the grains' own contact stiffness at the reference grain size, so the
// cutter is effectively rigid and grains cannot be pushed through its faces.
double default_cutter_normal_stiffness(int dim);

Material load_material(const std::string& name_or_path, const std::string& materials_dir = "");

// Same, from YAML text; `source` names it in error messages.
Material parse_material(const std::string& yaml_text, const std::string& source);

// Writes a card (engineering units) that parse_material reads back identically.
std::string material_to_yaml(const Material& m);

// Stable text of every physics-relevant property, for hashing specimen keys.
std::string material_fingerprint(const Material& m);

const char* to_string(NegativeDrawRule r);

// The engine's parameters that a card sets (grain and cement stiffness, friction, density,
// damping); the rest keep the engine's defaults.
struct SimulationParams;
SimulationParams simulation_params(const Material& m);

}  // namespace rockcut
