#include "core/engine/walls.h"

#include <stdexcept>

namespace rockcut {

// Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions of the triangle.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return a;
  double t = (p - a).dot(ab) / len2;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return a + t * ab;
}

FaceDistance face_distance(const WallFace& f, const Vec3& x) {
  FaceDistance out;
  if (f.kind == FaceKind::Plane) {
    out.distance = (x - f.a).dot(f.normal);
    out.normal = f.normal;
    out.point = x - out.distance * f.normal;
    return out;
  }
  out.point = f.kind == FaceKind::Triangle ? closest_point_on_triangle(x, f.a, f.b, f.c)
                                           : closest_point_on_segment(x, f.a, f.b);
  const Vec3 d = x - out.point;
  out.distance = d.norm();
  // A ball centre exactly on the face has no defined normal: fall back to the face's.
  out.normal = out.distance > 0.0 ? Vec3(d / out.distance) : f.normal;
  return out;
}

int WallSet::add_wall(const std::string& name, double normal_stiffness, double kn_ks,
                      double friction) {
  if (normal_stiffness <= 0.0 || kn_ks <= 0.0 || friction < 0.0)
    throw std::invalid_argument("wall '" + name + "': stiffness and friction must be positive");
  Wall w;
  w.name = name;
  w.normal_stiffness = normal_stiffness;
  w.kn_ks = kn_ks;
  w.friction = friction;
  walls_.push_back(w);
  return static_cast<int>(walls_.size()) - 1;
}

int WallSet::add_face(WallFace f) {
  f.force.setZero();
  faces_.push_back(f);
  const int index = static_cast<int>(faces_.size()) - 1;
  walls_.at(static_cast<std::size_t>(f.wall)).faces.push_back(index);
  return index;
}

int WallSet::add_plane(int wall, const std::string& face_name, const Vec3& point,
                       const Vec3& normal) {
  WallFace f;
  f.kind = FaceKind::Plane;
  f.name = face_name;
  f.wall = wall;
  f.a = point;
  f.normal = normal.normalized();
  return add_face(f);
}

int WallSet::add_triangle(int wall, const std::string& face_name, const Vec3& a, const Vec3& b,
                          const Vec3& c) {
  WallFace f;
  f.kind = FaceKind::Triangle;
  f.name = face_name;
  f.wall = wall;
  f.a = a;
  f.b = b;
  f.c = c;
  f.normal = (b - a).cross(c - a).normalized();
  return add_face(f);
}

int WallSet::add_segment(int wall, const std::string& face_name, const Vec3& a, const Vec3& b) {
  WallFace f;
  f.kind = FaceKind::Segment;
  f.name = face_name;
  f.wall = wall;
  f.a = a;
  f.b = b;
  // In-plane normal of a 2D segment (x-z plane): the left normal of a->b.
  const Vec3 t = (b - a).normalized();
  f.normal = Vec3(-t.z(), 0.0, t.x());
  return add_face(f);
}

void WallSet::translate(int wall, const Vec3& d) {
  Wall& w = walls_.at(static_cast<std::size_t>(wall));
  w.displacement += d;
  for (int fi : w.faces) {
    WallFace& f = faces_[static_cast<std::size_t>(fi)];
    f.a += d;
    f.b += d;
    f.c += d;
  }
}

Vec3 WallSet::wall_force(int wall) const {
  Vec3 sum = Vec3::Zero();
  for (int fi : walls_.at(static_cast<std::size_t>(wall)).faces)
    sum += faces_[static_cast<std::size_t>(fi)].force;
  return sum;
}

int WallSet::find_wall(const std::string& name) const {
  for (std::size_t i = 0; i < walls_.size(); ++i)
    if (walls_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace rockcut
