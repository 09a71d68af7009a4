// PDC cutters (brief section 5): rigid bodies made of named faces, one type per shape
// so that a new shape is a new CutterShape registered in cutter.cpp.
//
// Conventions: the cutter moves along +x, z is up, the rock's initial top surface is
// z = z_surface. Back rake wc tilts the cutting face so that its outward normal is
// (cos wc, 0, -sin wc): the top of the face leads the cutting edge and the body rises
// behind it. Side rake ws then rotates the whole cutter by +ws about the vertical axis
// through its lowest point. 2D cutters live in the x-z plane (y out of plane).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/engine/vec.h"
#include "core/engine/walls.h"

namespace rockcut {

struct CutterParams {
  std::string shape = "circular";  // circular | rectangular | polyline2d
  std::string edge = "sharp";      // sharp | chamfered | blunt
  double diameter = 13e-3;         // circular: disc diameter; polyline2d: segment length (m)
  double thickness = 8e-3;         // circular, rectangular: body depth behind the face (m)
  double width = 10e-3;            // rectangular: width across the cut, along y (m)
  double height = 10e-3;           // rectangular: height of the face (m)
  double chamfer_angle_deg = 45;   // from the face plane: the rock sees a rake wc + angle
  double chamfer_length = 0.5e-3;  // radial width of the chamfer in the face plane (m)
  double wearflat_length = 0.0;    // blunt: horizontal flat along x behind the edge (m)
  double back_rake_deg = 15;
  double side_rake_deg = 0;
  int segments = 96;  // facets around a circle
};

// 3D faces carry triangles, 2D faces segments. Triangles are wound so that
// (b - a) x (c - a) points out of the cutter; segments are ordered so that their left
// normal in the x-z plane (the one WallSet::add_segment takes) points out of the cutter.
struct CutterFace {
  std::string name;
  std::vector<std::array<Vec3, 3>> triangles;
  std::vector<std::array<Vec3, 2>> segments;
};

struct CutterGeometry {
  std::vector<CutterFace> faces;
  // The cutter's reference lowest point: the front-most of its lowest vertices on its
  // plane of symmetry (the cutting edge; the front of the wear flat for blunt cutters).
  // build() gives it in the build frame; place_cutter() after placement.
  Vec3 lowest_point = Vec3::Zero();
  bool is_2d() const;
};

class CutterShape {
 public:
  virtual ~CutterShape() = default;
  // Builds the cutter with its back rake applied (a wear flat must stay horizontal, so
  // the shape needs it) but no side rake, symmetric about y = 0.
  virtual CutterGeometry build(const CutterParams& p) const = 0;
  virtual std::string name() const = 0;
  // Shape-specific parameter checks (std::invalid_argument).
  virtual void validate(const CutterParams& p) const = 0;
  // The depth of cut must stay below this face height; label names it in messages.
  virtual double max_doc(const CutterParams& p) const = 0;
  virtual std::string max_doc_label() const = 0;
};

// Registry: "circular", "rectangular", "polyline2d"; an unknown name throws
// std::invalid_argument listing the known shapes.
const CutterShape& cutter_shape(const std::string& name);
std::vector<std::string> cutter_shape_names();

// Builds the cutter, rotated by back and side rake and translated so that its lowest
// point is at (x_lowest, y_centre, z_surface - doc). Validates first.
CutterGeometry place_cutter(const CutterParams& p, double doc, double x_lowest, double y_centre,
                            double z_surface);

// Throws std::invalid_argument with a message naming the offending parameter: side and
// back rake in [0, 90) deg, 0 < doc < face height (circular: diameter, rectangular:
// height, polyline2d: segment length), chamfer angle in (0, 90) deg, 0 < chamfer length
// < radius (rectangular: < height), wear flat >= 0, known edge and shape names.
void validate(const CutterParams& p, double doc);

// Adds the faces to a WallSet as one wall named `name` (triangles in 3D, segments in 2D);
// each WallFace keeps its cutter face's name. Returns the wall index.
int add_cutter_wall(WallSet& walls, const CutterGeometry& g, const std::string& name,
                    double normal_stiffness, double kn_ks, double friction);

// Rotation by +angle about the vertical axis (side rake).
Vec3 rotate_about_z(const Vec3& v, double angle_rad);
// Rotation that takes +x to (cos a, 0, -sin a) (back rake).
Vec3 rotate_about_y(const Vec3& v, double angle_rad);

}  // namespace rockcut
