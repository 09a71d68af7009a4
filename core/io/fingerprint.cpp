#include "core/io/fingerprint.h"

#include "core/base/fnv1a.h"

namespace rockcut {

std::string fingerprint_of(const Specimen& s) {
  Fnv1a h;
  for (const Vec3& p : s.position)
    for (int k = 0; k < 3; ++k) h.add(p[k]);
  for (double r : s.radius) h.add(r);
  for (std::int32_t z : s.zone) h.add(z);
  for (const BondRecord& b : s.bonds) {
    h.add(b.i);
    h.add(b.j);
    h.add(b.radius);
    h.add(b.tensile_strength);
    h.add(b.shear_strength);
  }
  return h.hex();
}

std::string fingerprint_of(const Table& t) {
  Fnv1a h;
  for (const Column& c : t.columns) {
    h.add(c.name);
    for (double v : c.values) h.add(v);
  }
  return h.hex();
}

}  // namespace rockcut
