// Active surface Ac (brief section 5): the projection, on the vertical plane normal to
// the cut (the y-z plane), of the part of the cutter below the rock surface left in
// its path. Closed forms of the study, and the geometric projection of any placed
// cutter against a flat or grooved rock profile (second passes, overlapping grooves).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/cutting/cutter.h"

namespace rockcut {

// Closed forms (angles in degrees, lengths in m, areas in m^2).
// Rectangular: Wc d cos ws.
double ac_rectangular(double width, double doc, double side_rake_deg);
// Circular segment of height h (clamped to [0, 2R]):
// Cs = R^2 acos((R-h)/R) - (R-h) sqrt(R^2 - (R-h)^2).
double circular_segment_area(double radius, double h);
// Circular: Cs(R, d / cos wc) cos wc cos ws with R = D/2.
double ac_circular(double diameter, double doc, double back_rake_deg, double side_rake_deg);

// The study's flat bookkeeping of the chamfer split, in the face plane (h = d / cos wc):
// Ac_face = Cs(R - L, h - L) cos wc cos ws, Ac_chamfer = Cs(R, h) cos wc cos ws - Ac_face.
struct AcSplit {
  double face = 0;
  double chamfer = 0;
};
AcSplit ac_split_bookkeeping(double diameter, double doc, double chamfer_length,
                             double back_rake_deg, double side_rake_deg);

// Rock top across the cut: height z(y) as a polyline with y non-decreasing; it holds
// its end values beyond its ends, y may be +-inf, and a repeated y is a vertical step
// (a groove wall).
struct RockProfile {
  std::vector<double> y, z;

  double height_at(double y) const;    // right limit at a vertical step
  double height_left(double y) const;  // left limit at a vertical step
  static RockProfile flat(double z);   // {(-inf, z), (inf, z)}
  // This rock after a pass of g along x: its top lowered to the cutter's lower outline
  // (the lower boundary of its y-z projection) where that is lower. In 2D the groove
  // spans the whole thickness, so the top drops to the cutter's lowest point.
  RockProfile carved_by(const CutterGeometry& g) const;
  // A flat top at z_surface with one earlier pass of cutter p at depth doc centred at y.
  static RockProfile with_groove(double z_surface, const CutterParams& p, double doc,
                                 double y_centre);
};

// Geometric Ac, exact for the faceted cutter (no rasterising): the y axis is cut at
// every projected vertex, at every break of the rock profile and wherever a projected
// edge crosses it; between two cuts each face's covered height is linear in y, so its
// value at the middle times the width is exact. Each (y, z) point counts for the face
// the rock meets first, the front-most one (largest x) there, so the body hidden behind
// the face and chamfer gets nothing. per_face lists every face of g (0 if not loaded).
// 3D: m^2. 2D: m^2 per metre of thickness (numerically the height below the rock, m).
struct ActiveSurface {
  double total = 0;
  std::map<std::string, double> per_face;
};
ActiveSurface active_surface(const CutterGeometry& g, const RockProfile& rock);

// Width (along y) over which the cutter is below the rock (2D: the unit thickness, 1 m).
double groove_width(const CutterGeometry& g, const RockProfile& rock);
// Mean depth of cut across the groove: Ac / groove width (0 where the cutter misses).
double mean_doc(const CutterGeometry& g, const RockProfile& rock);

}  // namespace rockcut
