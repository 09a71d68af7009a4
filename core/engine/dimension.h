// Dimension policies: the one engine runs spheres (3D) or disks (2D, plane strain).
// Vectors are 3-component in both; the 2D policy keeps the motion in the x-z plane
// (x along the cut, z up, as in 3D) and spins about y, the out-of-plane axis.
#pragma once

#include <numbers>

#include "core/engine/vec.h"

namespace rockcut {

// Cross-section properties of a parallel bond (brief section 2).
struct BondSection {
  double area = 0.0;     // A
  double inertia = 0.0;  // I, bending
  double polar = 0.0;    // J, twist (unused in 2D)
  bool has_twist = false;
};

struct Space3D {
  static constexpr int kDim = 3;
  static constexpr const char* kName = "3d";
  static double mass(double density, double r) {
    return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  static double moment_of_inertia(double mass, double r) { return 0.4 * mass * r * r; }
  static double ball_normal_stiffness(double contact_modulus, double r) {
    return 4.0 * r * contact_modulus;
  }
  // The two balls' stiffnesses in series.
  static double contact_stiffness(double contact_modulus, double ri, double rj) {
    return 4.0 * contact_modulus * ri * rj / (ri + rj);
  }
  static BondSection bond_section(double rb) {
    const double r2 = rb * rb;
    return {std::numbers::pi * r2, std::numbers::pi * r2 * r2 / 4.0,
            std::numbers::pi * r2 * r2 / 2.0, true};
  }
  static double ball_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
  static double box_volume(const Vec3& lo, const Vec3& hi) {
    const Vec3 d = hi - lo;
    return d.x() * d.y() * d.z();
  }
  static void project_translation(Vec3&) {}
  static void project_rotation(Vec3&) {}
};

struct Plane2D {
  static constexpr int kDim = 2;
  static constexpr const char* kName = "2d";
  static constexpr double kThickness = 1.0;  // m, out of plane
  static double mass(double density, double r) {
    return density * std::numbers::pi * r * r * kThickness;
  }
  static double moment_of_inertia(double mass, double r) { return 0.5 * mass * r * r; }
  static double ball_normal_stiffness(double contact_modulus, double) {
    return 2.0 * kThickness * contact_modulus;
  }
  static double contact_stiffness(double contact_modulus, double, double) {
    return kThickness * contact_modulus;
  }
  static BondSection bond_section(double rb) {
    return {2.0 * rb * kThickness, 2.0 / 3.0 * kThickness * rb * rb * rb, 1.0, false};
  }
  static double ball_volume(double r) { return std::numbers::pi * r * r * kThickness; }
  static double box_volume(const Vec3& lo, const Vec3& hi) {
    const Vec3 d = hi - lo;
    return d.x() * d.z() * kThickness;
  }
  static void project_translation(Vec3& v) { v.y() = 0.0; }
  static void project_rotation(Vec3& w) {
    w.x() = 0.0;
    w.z() = 0.0;
  }
};

}  // namespace rockcut
