// Confinement (brief section 5): the mud pressure p_m on the specimen's current outer
// surface, as forces on the surface balls. Each method is a small type behind one
// narrow interface; the caller re-evaluates it every few steps and copies the result
// into ParticleArrays::external.
//
// All forces are linear in the pressure: ramp the confinement up by scaling p (or the
// forces), the surface found is the same.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/engine/vec.h"

namespace rockcut {

// The cutter as seen by the confinement: opaque, so it keeps the mud off the balls it
// touches (the 3D lamp: within a grain diameter of it; mud fills any wider gap).
// The container walls are not occluders: they only hold the specimen in place.
// 3D methods use the triangles, 2D methods the segments (polylines in the x-z plane).
struct Occluder {
  std::vector<std::array<Vec3, 3>> triangles;
  std::vector<std::array<Vec3, 2>> segments;
};

class Confinement {
 public:
  virtual ~Confinement() = default;
  // Computes the pressure force on every ball (N) into `force` (resized to x.size(),
  // zeros for unloaded balls).
  virtual void compute(const std::vector<Vec3>& x, const std::vector<double>& r,
                       const Occluder& opaque, std::vector<Vec3>& force) = 0;
  virtual std::string name() const = 0;
  // The mud's own force on the occluder (the cutter) in the last compute, N: the pressure
  // on its faces that no rock or debris covers. Through a pile of debris pressed against
  // the cutter face the mud pushes the cutter back; on the uncovered rest of the cutter
  // it pushes it forward, so a cutter in mud feels only what the rock adds (a closed body
  // in a uniform pressure feels no net force). Along the cut (x) and across it (y) only:
  // nothing shines from below, so the vertical part is not represented
  // (docs/cutting-experiments.md).
  virtual Vec3 occluder_force() const { return Vec3::Zero(); }
};

// The mud's pressure acts on the body the container holds: the largest fragment
// (`fragment` labels each ball, as Simulation::fragments() does). A grain or chip
// that has come off is surrounded by mud, whose pressure sums to nothing on it; lamps
// shining from above and the sides only, or a chain hung on it, would drive it at tens
// of m/s (120 m/s grains were measured in a 20 MPa thesis cut). Loose pieces are
// neither loaded nor in the way of the light; `force` gets zeros for them.
void confine_largest_fragment(Confinement& method, const std::vector<Vec3>& x,
                              const std::vector<double>& r,
                              const std::vector<std::uint32_t>& fragment, const Occluder& opaque,
                              std::vector<Vec3>& force);

// Takes the balls marked `loose` out of their fragments: each becomes a fragment of its
// own (the mud flows through it, so it is neither loaded nor in the way of the light), and
// the others keep theirs, labelled by their smallest remaining index as before.
void detach_from_fragments(std::vector<std::uint32_t>& fragment, const std::vector<char>& loose);

// 3D "shining lamp". Lamps at infinity shine on the body; a ball lit by lamp k receives
// F = p * A_lit * d_k, with d_k the direction the light travels and A_lit the part of
// the ball's silhouette not hidden by balls or the cutter nearer to the lamp.
//
// Quadrature: five lamps of weight 1, light travelling d = -z (from above), +x, -x, +y
// and -y (from the sides); nothing shines from below (the bottom rests on the floor).
// A fully lit flat face of area A and outward normal n with n_z >= 0 is seen by the
// lamp above with projected area A n_z, and by exactly one lamp of each side pair, the
// one with d . n < 0, with projected area A |n_x| (resp. A |n_y|). That lamp's
// direction is d = -sign(n_x) e_x, so its force is p A |n_x| (-sign(n_x)) e_x =
// -p A n_x e_x. Summing the three lamps that see the face:
//   F = -p A (n_z e_z + n_x e_x + n_y e_y) = -p A n,
// the pressure p on the face along its inward normal, exactly, for every orientation
// with n_z >= 0. A face is lit by a lamp only where nothing is in front of it; concave
// places (groove walls) get the lamps that reach them.
//
// Implementation: one depth buffer per lamp on a pixel grid perpendicular to the
// light. Every ball is rasterised with its exact sphere depth per pixel (the surface
// point nearest to the lamp along that pixel's ray), the cutter triangles with their
// plane depth, kept as where the ray enters and leaves the cutter; a pixel belongs to
// the nearest ball, ties to the lower index, unless the cutter is in front of it and
// leaves the ray within a smallest grain diameter of it (a ball pressed on the cutter:
// no mud between them; through a wider gap, the clearance under the cutter's body or
// the room under its raked face, the mud reaches the rock and the ball stays lit). A
// ball's lit area is its pixel count times the pixel area (pixel centres sampled). The grid is
// aligned to multiples of the pixel size, so the result does not jitter as the body's bounds move.
// Balls go front to back and 8 x 8 pixel tiles keep their farthest depth, so the hidden bulk is
// rejected a tile at a time. Bands of 8 rows are rasterised in parallel (oneTBB); each pixel is
// written by one task only and the minimum is order-free, so the forces are bit-identical on any
// thread count.
//
// A packing whose projection has holes lets that light pass: a simple cubic lattice
// seen along an axis is only pi/4 covered. Real (random, many layers deep) specimens
// and close packings cover their silhouette; the balls lit through the first layer's
// gaps are loaded, as they are part of the outer surface.
class ShiningLamp : public Confinement {
 public:
  static constexpr int kLamps = 5;
  // Default pixel size as a fraction of the smallest radius.
  static constexpr double kDefaultPixelFraction = 0.25;
  // Guard against a runaway ball blowing up the grid.
  static constexpr std::size_t kMaxPixelsPerLamp = std::size_t{1} << 27;

  // pressure in Pa; pixel_size in m, <= 0 for kDefaultPixelFraction * r_min.
  explicit ShiningLamp(double pressure, double pixel_size = 0.0);

  void compute(const std::vector<Vec3>& x, const std::vector<double>& r, const Occluder& opaque,
               std::vector<Vec3>& force) override;
  std::string name() const override { return "shining_lamp"; }

  double pressure() const { return pressure_; }
  void set_pressure(double p) { pressure_ = p; }
  // The direction each lamp's light travels, in the order used by lit_area().
  static const std::array<Vec3, kLamps>& directions();
  // Total ball area lit by each lamp in the last compute, m^2.
  const std::array<double, kLamps>& lit_area() const { return lit_area_; }
  // The occluder's area lit by each lamp in the last compute (within the balls' grid), m^2.
  const std::array<double, kLamps>& occluder_lit_area() const { return occluder_lit_area_; }
  // p times the occluder's lit area along each side lamp's light: the x lamps' areas cover
  // the same window (the balls' y-z extent), so the uncovered cutter above it cancels.
  Vec3 occluder_force() const override;
  // Pixel size used by the last compute, m.
  double last_pixel_size() const { return last_pixel_; }

 private:
  // One lamp's z-buffer: which ball (or the cutter) each pixel sees first, and the
  // pixel count of each ball (count_), in five steps.
  void shine(int lamp, const std::vector<Vec3>& x, const std::vector<double>& r,
             const Occluder& opaque, double h);
  struct Image {
    double u0 = 0.0, v0 = 0.0, h = 0.0, ih = 0.0;  // origin, pixel size and its inverse
    std::int64_t nu = 0, nv = 0;                   // pixels along u and v
    std::size_t npix = 0, nbands = 0;              // pixels, bands of kTile rows
    double near_min = 0.0, near_max = 0.0;         // the balls' nearest points' range
  };
  Image project(int lamp, const std::vector<Vec3>& x, const std::vector<double>& r, double h);
  // Balls front to back (counting sort on the nearest point): only speed depends on it.
  void sort_front_to_back(const Image& im, const std::vector<double>& r);
  // Balls and cutter triangles bucketed by the bands of rows they cover.
  void bucket_balls_and_cutter(const Image& im, int lamp, const std::vector<double>& r,
                               const Occluder& opaque);
  // The cutter's entry and exit depths, then the nearest ball, per pixel, band by band.
  void rasterise(const Image& im, const std::vector<double>& r);
  // The pixels where the cutter keeps the mud off, and each ball's lit pixels.
  void shade_cutter_contact(const Image& im, std::size_t n);

  double pressure_;
  double pixel_size_;
  std::array<double, kLamps> lit_area_{};
  std::array<double, kLamps> occluder_lit_area_{};
  std::size_t occluder_pixels_ = 0;  // of the lamp being shone
  double last_pixel_ = 0.0;
  struct ImageTriangle {
    double u[3], v[3], w[3];
    double inv_area2;
  };
  // Scratch kept between calls to avoid reallocating the grids every evaluation.
  std::vector<double> depth_, tile_far_, cutter_near_, cutter_far_;
  std::vector<std::int32_t> owner_;
  std::vector<std::uint32_t> band_start_, band_items_, tri_start_, tri_items_;
  std::vector<std::uint32_t> bin_start_, order_, fill_, count_;
  std::vector<std::array<double, 3>> uvw_;
  std::vector<ImageTriangle> tris_;
};

// 2D "spanning chain" (disks in the x-z plane, out-of-plane thickness t). A membrane of
// surface particles over the top surface only, from the cutter to the right wall and
// from the cutter's back (or its tip, where nothing overhangs) to the left wall.
//
// Surface particles are those visible from above: a 1D depth buffer along x, sampled
// every r_min / 8 between the walls, keeps the highest disk surface per sample; a
// sample where the cutter (its segments) lies on the disks (above every disk, within a
// smallest grain diameter of the highest) is shadowed; mud fills wider gaps. The
// visible particles, ordered by centre x, are joined into segments; the chain is split
// at each shadowed run, so it stops at the cutter. Each segment between particles i, j
// carries p * L * t along its normal into the rock, (t_z, 0, -t_x) for the unit tangent
// t pointing along +x, half to each end. The end segments run level from the first
// (last) particle to the wall or to the edge of the cutter's shadow; the walls and the
// cutter take no confinement load, so the end particle carries all of it. The total
// force of a piece from point a to point b is then p t (b_z - a_z, 0, -(b_x - a_x)):
// downward p t (x_right - x_left - shadow) over the whole top.
class SpanningChain : public Confinement {
 public:
  // One continuous stretch of membrane between a wall or the cutter and the next.
  struct Piece {
    std::vector<std::uint32_t> particles;  // ordered by x
    double x_begin = 0.0, x_end = 0.0;     // where the end segments reach, m
  };
  static constexpr double kDefaultSampleFraction = 0.125;  // of r_min

  // x_left, x_right: the container's inner wall positions; thickness t in m.
  SpanningChain(double pressure, double x_left, double x_right, double thickness = 1.0);

  void compute(const std::vector<Vec3>& x, const std::vector<double>& r, const Occluder& opaque,
               std::vector<Vec3>& force) override;
  std::string name() const override { return "spanning_chain"; }

  double pressure() const { return pressure_; }
  void set_pressure(double p) { pressure_ = p; }
  void set_walls(double x_left, double x_right) {
    x_left_ = x_left;
    x_right_ = x_right;
  }
  // Sample spacing in m; <= 0 (the default) for kDefaultSampleFraction * r_min.
  void set_sample_size(double s) { sample_size_ = s; }

  // Pairs of consecutive chain particles from the last compute (end segments excluded).
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& last_chain() const { return chain_; }
  const std::vector<Piece>& last_pieces() const { return pieces_; }
  // Length along x shadowed by the cutter in the last compute, m.
  double last_shadow_length() const { return shadow_; }
  // Across each shadow (the cutter) the membrane meets the cutter's front at the first
  // node of the piece after it and its back at the last node of the piece before it: the
  // mud above those points pushes the cutter along +x by p t (z_front - z_back).
  Vec3 occluder_force() const override { return occluder_force_; }

 private:
  double pressure_, x_left_, x_right_, thickness_;
  double sample_size_ = 0.0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chain_;
  std::vector<Piece> pieces_;
  double shadow_ = 0.0;
  Vec3 occluder_force_ = Vec3::Zero();
};

}  // namespace rockcut
