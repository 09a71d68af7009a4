// Rigid walls: kinematic bodies made of named faces (planes, triangles, segments).
// Walls touch balls only. Every face is its own force sensor, so a cutter built from
// faces reports the force on its cutting face, chamfer and flat separately.
#pragma once

#include <string>
#include <vector>

#include "core/engine/vec.h"

namespace rockcut {

enum class FaceKind { Plane, Triangle, Segment };

struct WallFace {
  FaceKind kind = FaceKind::Plane;
  std::string name;
  int wall = 0;  // owning wall
  // Plane: a = point on plane, normal = unit normal pointing to the side balls live on.
  // Triangle: a, b, c. Segment: a, b (2D polylines and cutter edges).
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  Vec3 c = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  Vec3 force = Vec3::Zero();  // received from balls during the last step, N
};

// A wall is a convex rigid body (a plane, a flat polygon, a cutter): it touches a ball
// at one point, through the nearest of its faces (Simulation::compute_wall_forces). A
// concave fixture is built from several walls.
struct Wall {
  std::string name;
  Vec3 velocity = Vec3::Zero();   // m/s, translation only
  double normal_stiffness = 1e8;  // N/m, combined in series with the ball's
  double kn_ks = 1.0;
  double friction = 0.0;
  bool active = true;
  Vec3 displacement = Vec3::Zero();  // accumulated since creation, m
  std::vector<int> faces;            // indices into the face list
};

// Closest point of a face to x; for planes the foot of the perpendicular.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b);

// Signed distance from x to the face and the unit normal pointing from the face to x.
// Planes are one-sided: a ball behind the plane has a negative distance.
struct FaceDistance {
  double distance = 0.0;
  Vec3 normal = Vec3::UnitZ();
  Vec3 point = Vec3::Zero();
};
FaceDistance face_distance(const WallFace& f, const Vec3& x);

class WallSet {
 public:
  // Adds a wall and returns its index.
  int add_wall(const std::string& name, double normal_stiffness, double kn_ks, double friction);
  int add_plane(int wall, const std::string& face_name, const Vec3& point, const Vec3& normal);
  int add_triangle(int wall, const std::string& face_name, const Vec3& a, const Vec3& b,
                   const Vec3& c);
  int add_segment(int wall, const std::string& face_name, const Vec3& a, const Vec3& b);

  void translate(int wall, const Vec3& d);
  Vec3 wall_force(int wall) const;               // sum of its faces' forces
  int find_wall(const std::string& name) const;  // -1 if none

  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<WallFace>& faces() { return faces_; }
  const std::vector<WallFace>& faces() const { return faces_; }

 private:
  int add_face(WallFace f);
  std::vector<Wall> walls_;
  std::vector<WallFace> faces_;
};

}  // namespace rockcut
