// A specimen: a packed, bonded assembly of balls, as generated once and cached on disk.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/engine/vec.h"

namespace rockcut {

struct Material;

// One parallel bond as installed: which balls, its radius and its drawn strengths.
struct BondRecord {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double radius = 0.0;            // Rb = lambda * min(Ri, Rj), m
  double tensile_strength = 0.0;  // sigma_c, Pa
  double shear_strength = 0.0;    // tau_c, Pa
};

// A horizontal band of the specimen with coarser particles (brief section 3).
struct SizeZone {
  double z_min = 0.0;              // m
  double z_max = 0.0;              // m
  double radius_multiplier = 1.0;  // applied to the material's R_min and R_max
};

struct SpecimenSpec {
  int dim = 3;
  Vec3 box_lo = Vec3::Zero();  // m; in 2D the y extent is ignored (thickness 1 m)
  Vec3 box_hi = Vec3::Zero();
  std::vector<SizeZone> zones;  // empty = one zone, the material's sizes
  std::uint64_t seed = 1;
  // Stable text of everything above plus the material; hashed into the cache key.
  std::string fingerprint(const Material& m) const;
};

struct Specimen {
  int dim = 3;
  Vec3 box_lo = Vec3::Zero();
  Vec3 box_hi = Vec3::Zero();
  std::vector<Vec3> position;  // m
  std::vector<double> radius;  // m
  std::vector<std::int32_t> zone;
  std::vector<BondRecord> bonds;
  double porosity = 0.0;  // reached (1 - ball volume / box volume, overlaps ignored)
  std::string key;        // hash of the SpecimenSpec + material that made it
  std::string material_name;
  std::uint64_t seed = 0;
  std::size_t size() const { return radius.size(); }
};

}  // namespace rockcut
