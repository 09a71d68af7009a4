// Radius-expansion packing and bond installation (brief section 3), as PFC's
// material genesis: place balls at reduced radii, grow them to the target porosity,
// settle, bring the assembly to a small isotropic stress, drop floaters, bond.
#pragma once

#include <cstdint>
#include <string>

#include "core/engine/specimen.h"

namespace rockcut {

struct Material;

struct GenerationReport {
  std::size_t balls = 0;
  std::size_t floaters_removed = 0;
  std::size_t bonds = 0;
  double porosity_target = 0.0;
  double porosity_after_growth = 0.0;  // equals the target by construction
  double porosity = 0.0;               // reached, after seating and floater removal
  double seating_stress = 0.0;         // mean stress reached before bonding, Pa
  std::int64_t steps = 0;
  double wall_s = 0.0;
};

// Packs and bonds a specimen in the box of `spec`; deterministic in the seed,
// independent of `threads`.
Specimen generate_specimen(const Material& m, const SpecimenSpec& spec, int threads,
                           GenerationReport* report = nullptr);

// Packings are made with this contact modulus whatever the card says (the packing is
// geometry; the seating stress it locks in scales with Ec / kPackingModulus).
inline constexpr double kPackingModulus = 4.0e9;

// Sets each bond's radius (lambda min(Ri, Rj)) and draws its strengths from the card,
// reproducibly from the specimen's seed, in bond order.
void install_bond_strengths(Specimen& s, const Material& m);

// Draws a bond strength from N(mean, std) under the card's negative-draw rule.
class Rng;
double draw_strength(Rng& rng, double mean, double std, bool resample_negative);

// Generated once per (material, box, zones, seed), cached as HDF5 under cache_dir.
Specimen cached_or_generated(const Material& m, const SpecimenSpec& spec, int threads,
                             const std::string& cache_dir, bool* was_cached = nullptr);

// Default specimen cache: $ROCKCUT_CACHE_DIR, else <source>/results/specimens.
std::string default_specimen_cache_dir();

// Whether cached_or_generated would load the specimen of this key rather than build it.
bool specimen_in_cache(const std::string& cache_dir, const std::string& key);

// One core's seconds to pack and bond a specimen of about `particles` balls (growth,
// seating, floaters, bonds): a fit on measured generations (docs/cutting.md, "What a
// study costs"), for planning.
double estimate_generation_seconds(double particles);

}  // namespace rockcut
