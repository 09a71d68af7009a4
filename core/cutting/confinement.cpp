#include "core/cutting/confinement.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rockcut {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Pixel owners: ball indices, the cutter below every ball (it wins depth ties), and
// an empty marker above them all, so "lower (depth, owner) wins" needs no cases.
constexpr std::int32_t kOpaque = -1;
constexpr std::int32_t kEmpty = std::numeric_limits<std::int32_t>::max();
constexpr std::size_t kTile = 8;  // rows per band, columns per depth tile

// Lamp k looks along w = sign * x[w_axis]; its image plane has axes u and v.
struct LampFrame {
  int u_axis, v_axis, w_axis;
  double sign;
};
constexpr std::array<LampFrame, ShiningLamp::kLamps> kFrames{{
    {0, 1, 2, -1.0},  // light travelling -z: from above
    {1, 2, 0, +1.0},  // +x: lamp on the -x side
    {1, 2, 0, -1.0},  // -x
    {0, 2, 1, +1.0},  // +y
    {0, 2, 1, -1.0},  // -y
}};

double min_radius(const std::vector<double>& r) {
  double rmin = kInf;
  for (const double ri : r) rmin = std::min(rmin, ri);
  if (!(rmin > 0.0) || !std::isfinite(rmin)) {
    throw std::invalid_argument("confinement: radii must be positive and finite");
  }
  return rmin;
}

// First and last cell index whose centre (origin + (k + 0.5) h) lies in [lo, hi],
// clamped to [0, n); empty when first > last. Takes 1 / h: this runs per ball and row.
std::pair<std::int64_t, std::int64_t> cell_range(double lo, double hi, double origin, double inv_h,
                                                 std::int64_t n) {
  const auto first = static_cast<std::int64_t>(std::ceil((lo - origin) * inv_h - 0.5));
  const auto last = static_cast<std::int64_t>(std::floor((hi - origin) * inv_h - 0.5));
  return {std::max<std::int64_t>(first, 0), std::min<std::int64_t>(last, n - 1)};
}

// Buckets `count` items by the bands of kTile rows they cover (CSR, in item order):
// items[start[b]..start[b + 1]) are band b's. `rows_of` gives an item's first and last row.
template <class ItemOf, class RowsOf>
void bucket(std::size_t nbands, std::vector<std::uint32_t>& fill, std::size_t count,
            ItemOf&& item_of, RowsOf&& rows_of, std::vector<std::uint32_t>& start,
            std::vector<std::uint32_t>& items) {
  start.assign(nbands + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    const auto [j0, j1] = rows_of(item_of(k));
    if (j0 > j1) continue;
    for (auto b = static_cast<std::size_t>(j0) / kTile; b <= static_cast<std::size_t>(j1) / kTile;
         ++b) {
      ++start[b + 1];
    }
  }
  for (std::size_t b = 0; b < nbands; ++b) start[b + 1] += start[b];
  items.resize(start[nbands]);
  fill.assign(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = item_of(k);
    const auto [j0, j1] = rows_of(i);
    if (j0 > j1) continue;
    for (auto b = static_cast<std::size_t>(j0) / kTile; b <= static_cast<std::size_t>(j1) / kTile;
         ++b) {
      items[fill[b]++] = i;
    }
  }
}

}  // namespace

// --- ShiningLamp ----------------------------------------------------------------------

ShiningLamp::ShiningLamp(double pressure, double pixel_size)
    : pressure_(pressure), pixel_size_(pixel_size) {}

const std::array<Vec3, ShiningLamp::kLamps>& ShiningLamp::directions() {
  static const std::array<Vec3, kLamps> d{-Vec3::UnitZ(), Vec3::UnitX(), -Vec3::UnitX(),
                                          Vec3::UnitY(), -Vec3::UnitY()};
  return d;
}

void ShiningLamp::compute(const std::vector<Vec3>& x, const std::vector<double>& r,
                          const Occluder& opaque, std::vector<Vec3>& force) {
  if (x.size() != r.size()) throw std::invalid_argument("ShiningLamp: x and r sizes differ");
  if (x.size() >= static_cast<std::size_t>(kEmpty)) {
    throw std::invalid_argument("ShiningLamp: too many balls");
  }
  force.assign(x.size(), Vec3::Zero());
  lit_area_.fill(0.0);
  occluder_lit_area_.fill(0.0);
  if (x.empty()) return;
  const double h = pixel_size_ > 0.0 ? pixel_size_ : kDefaultPixelFraction * min_radius(r);
  last_pixel_ = h;
  const double pixel_area = h * h;
  for (int k = 0; k < kLamps; ++k) {
    shine(k, x, r, opaque, h);
    const Vec3 f = pressure_ * pixel_area * directions()[static_cast<std::size_t>(k)];
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (count_[i] == 0) continue;
      total += count_[i];
      force[i] += static_cast<double>(count_[i]) * f;
    }
    lit_area_[static_cast<std::size_t>(k)] = static_cast<double>(total) * pixel_area;
    occluder_lit_area_[static_cast<std::size_t>(k)] =
        static_cast<double>(occluder_pixels_) * pixel_area;
  }
}

Vec3 ShiningLamp::occluder_force() const {
  Vec3 f = Vec3::Zero();
  for (std::size_t k = 1; k < kLamps; ++k) f += pressure_ * occluder_lit_area_[k] * directions()[k];
  return f;
}

void ShiningLamp::shine(int lamp, const std::vector<Vec3>& x, const std::vector<double>& r,
                        const Occluder& opaque, double h) {
  const Image im = project(lamp, x, r, h);
  sort_front_to_back(im, r);
  bucket_balls_and_cutter(im, lamp, r, opaque);
  rasterise(im, r);
  shade_cutter_contact(im, r.size());
}

// The balls in the lamp's image coordinates, and the pixel grid over their silhouettes.
ShiningLamp::Image ShiningLamp::project(int lamp, const std::vector<Vec3>& x,
                                        const std::vector<double>& r, double h) {
  const LampFrame& fr = kFrames[static_cast<std::size_t>(lamp)];
  const std::size_t n = x.size();
  uvw_.resize(n);
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf, near_min = kInf, near_max = -kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = x[i][fr.u_axis], v = x[i][fr.v_axis], w = fr.sign * x[i][fr.w_axis];
    uvw_[i] = {u, v, w};
    umin = std::min(umin, u - r[i]);
    umax = std::max(umax, u + r[i]);
    vmin = std::min(vmin, v - r[i]);
    vmax = std::max(vmax, v + r[i]);
    near_min = std::min(near_min, w - r[i]);
    near_max = std::max(near_max, w - r[i]);
  }
  // The grid spans the balls' silhouettes only: light elsewhere reaches no ball.
  Image im;
  im.h = h;
  im.u0 = std::floor(umin / h) * h;
  im.v0 = std::floor(vmin / h) * h;
  im.ih = 1.0 / h;
  const double u0 = im.u0, v0 = im.v0;
  const double nu_d = std::ceil((umax - u0) / h), nv_d = std::ceil((vmax - v0) / h);
  if (!std::isfinite(nu_d) || !std::isfinite(nv_d) || !std::isfinite(near_max - near_min) ||
      nu_d * nv_d > static_cast<double>(kMaxPixelsPerLamp)) {
    throw std::invalid_argument("ShiningLamp: positions non-finite or body too large for the grid");
  }
  im.nu = std::max<std::int64_t>(1, static_cast<std::int64_t>(nu_d));
  im.nv = std::max<std::int64_t>(1, static_cast<std::int64_t>(nv_d));
  im.npix = static_cast<std::size_t>(im.nu * im.nv);
  im.nbands = (static_cast<std::size_t>(im.nv) + kTile - 1) / kTile;
  im.near_min = near_min;
  im.near_max = near_max;
  const std::size_t npix = im.npix;
  depth_.assign(npix, kInf);
  owner_.assign(npix, kEmpty);
  cutter_near_.assign(npix, kInf);
  cutter_far_.assign(npix, -kInf);
  return im;
}

void ShiningLamp::sort_front_to_back(const Image& im, const std::vector<double>& r) {
  // Front to back (counting sort on the nearest point, bins of 4 pixels): hidden balls
  // then meet tiles already filled nearer and are skipped whole. Only speed depends on
  // this order; the result does not.
  const std::size_t n = r.size();
  const double near_min = im.near_min, near_max = im.near_max;
  const double bin = std::max(4.0 * im.h, (near_max - near_min) / static_cast<double>(4 * n + 16));
  const auto nbins = static_cast<std::size_t>((near_max - near_min) / bin) + 1;
  bin_start_.assign(nbins + 1, 0);
  auto bin_of = [&](std::size_t i) {
    return std::min(nbins - 1, static_cast<std::size_t>((uvw_[i][2] - r[i] - near_min) / bin));
  };
  for (std::size_t i = 0; i < n; ++i) ++bin_start_[bin_of(i) + 1];
  for (std::size_t k = 0; k < nbins; ++k) bin_start_[k + 1] += bin_start_[k];
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    order_[bin_start_[bin_of(i)]++] = static_cast<std::uint32_t>(i);
}

void ShiningLamp::bucket_balls_and_cutter(const Image& im, int lamp, const std::vector<double>& r,
                                          const Occluder& opaque) {
  // Bucket balls and triangles by the bands of rows they cover (CSR, fixed order).
  const LampFrame& fr = kFrames[static_cast<std::size_t>(lamp)];
  const std::size_t n = r.size(), nbands = im.nbands;
  const double v0 = im.v0, ih = im.ih;
  const std::int64_t nv = im.nv;
  bucket(
      nbands, fill_, n, [&](std::size_t k) { return order_[k]; },
      [&](std::uint32_t i) { return cell_range(uvw_[i][1] - r[i], uvw_[i][1] + r[i], v0, ih, nv); },
      band_start_, band_items_);

  // Cutter triangles in image coordinates; edge-on ones cover no pixel centre.
  tris_.clear();
  for (const auto& t : opaque.triangles) {
    ImageTriangle q{};
    for (std::size_t c = 0; c < 3; ++c) {
      q.u[c] = t[c][fr.u_axis];
      q.v[c] = t[c][fr.v_axis];
      q.w[c] = fr.sign * t[c][fr.w_axis];
    }
    const double area2 =
        (q.u[1] - q.u[0]) * (q.v[2] - q.v[0]) - (q.u[2] - q.u[0]) * (q.v[1] - q.v[0]);
    const double scale = std::max({std::abs(q.u[1] - q.u[0]), std::abs(q.u[2] - q.u[0]),
                                   std::abs(q.v[1] - q.v[0]), std::abs(q.v[2] - q.v[0])});
    if (!(std::abs(area2) > 1e-12 * scale * scale)) continue;
    q.inv_area2 = 1.0 / area2;
    tris_.push_back(q);
  }
  bucket(
      nbands, fill_, tris_.size(), [](std::size_t k) { return static_cast<std::uint32_t>(k); },
      [&](std::uint32_t t) {
        const ImageTriangle& q = tris_[t];
        return cell_range(std::min({q.v[0], q.v[1], q.v[2]}), std::max({q.v[0], q.v[1], q.v[2]}),
                          v0, ih, nv);
      },
      tri_start_, tri_items_);
}

void ShiningLamp::rasterise(const Image& im, const std::vector<double>& r) {
  // Conservative farthest depth per tile of kTile x kTile pixels (hierarchical z).
  const std::size_t nbands = im.nbands;
  const double u0 = im.u0, v0 = im.v0, h = im.h, ih = im.ih;
  const std::int64_t nu = im.nu, nv = im.nv;
  const std::size_t tiles_u = (static_cast<std::size_t>(nu) + kTile - 1) / kTile;
  tile_far_.assign(nbands * tiles_u, kInf);

  // Each band owns its rows: tasks never share a pixel, and the per-pixel minimum of
  // (depth, owner) does not depend on the order candidates arrive in.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nbands), [&](const auto& range) {
    for (std::size_t b = range.begin(); b != range.end(); ++b) {
      const auto row_lo = static_cast<std::int64_t>(b * kTile);
      const std::int64_t row_hi = std::min<std::int64_t>(row_lo + kTile, nv) - 1;
      double* far = tile_far_.data() + b * tiles_u;
      // Column-wise maxima first: independent lanes the compiler vectorises, where one
      // running maximum would be a chain of 64 dependent operations.
      auto refresh = [&](std::size_t t) {
        const auto c_lo = static_cast<std::int64_t>(t * kTile);
        const std::int64_t width = std::min<std::int64_t>(kTile, nu - c_lo);
        double col[kTile];
        std::fill(col, col + kTile, -kInf);
        for (std::int64_t j = row_lo; j <= row_hi; ++j) {
          const double* dep = depth_.data() + j * nu + c_lo;
          if (width == kTile) {
            for (std::size_t c = 0; c < kTile; ++c) col[c] = col[c] > dep[c] ? col[c] : dep[c];
          } else {
            for (std::int64_t c = 0; c < width; ++c) col[c] = std::max(col[c], dep[c]);
          }
        }
        far[t] = *std::max_element(col, col + kTile);
      };

      // The cutter's entry and exit depths along each ray; balls are set against them below.
      for (std::uint32_t k = tri_start_[b]; k < tri_start_[b + 1]; ++k) {
        const ImageTriangle& q = tris_[tri_items_[k]];
        const auto [j0, j1] = cell_range(std::min({q.v[0], q.v[1], q.v[2]}),
                                         std::max({q.v[0], q.v[1], q.v[2]}), v0, ih, nv);
        const auto [c0, c1] = cell_range(std::min({q.u[0], q.u[1], q.u[2]}),
                                         std::max({q.u[0], q.u[1], q.u[2]}), u0, ih, nu);
        for (std::int64_t j = std::max(j0, row_lo); j <= std::min(j1, row_hi); ++j) {
          const double pv = v0 + (static_cast<double>(j) + 0.5) * h;
          for (std::int64_t c = c0; c <= c1; ++c) {
            const double pu = u0 + (static_cast<double>(c) + 0.5) * h;
            // Barycentric weights; a small tolerance closes cracks along shared edges.
            const double l1 =
                ((pu - q.u[0]) * (q.v[2] - q.v[0]) - (q.u[2] - q.u[0]) * (pv - q.v[0])) *
                q.inv_area2;
            const double l2 =
                ((q.u[1] - q.u[0]) * (pv - q.v[0]) - (pu - q.u[0]) * (q.v[1] - q.v[0])) *
                q.inv_area2;
            const double l0 = 1.0 - l1 - l2;
            constexpr double kTol = -1e-9;
            if (l0 < kTol || l1 < kTol || l2 < kTol) continue;
            const double d = l0 * q.w[0] + l1 * q.w[1] + l2 * q.w[2];
            const auto p = static_cast<std::size_t>(j * nu + c);
            // Where the ray enters the cutter and where it leaves it (the cutter is convex).
            cutter_near_[p] = std::min(cutter_near_[p], d);
            cutter_far_[p] = std::max(cutter_far_[p], d);
          }
        }
      }
      for (std::uint32_t k = band_start_[b]; k < band_start_[b + 1]; ++k) {
        const std::uint32_t i = band_items_[k];
        const auto [uc, vc, wc] = uvw_[i];
        const double ri = r[i], r2 = ri * ri, near = wc - ri;
        const auto [cb0, cb1] = cell_range(uc - ri, uc + ri, u0, ih, nu);
        if (cb0 > cb1) continue;
        const auto t0 = static_cast<std::size_t>(cb0) / kTile;
        const auto t1 = static_cast<std::size_t>(cb1) / kTile;
        // Whole tiles whose every pixel is nearer than the ball's nearest point are
        // skipped: the ball cannot win any of their pixels.
        bool any = false;
        for (std::size_t t = t0; t <= t1 && !any; ++t) any = !(near > far[t]);
        if (!any) continue;
        const auto id = static_cast<std::int32_t>(i);
        const auto [j0, j1] = cell_range(vc - ri, vc + ri, v0, ih, nv);
        std::uint64_t written = 0;  // tiles t0 + bit (wider balls refresh all their tiles)
        for (std::int64_t j = std::max(j0, row_lo); j <= std::min(j1, row_hi); ++j) {
          const double dv = v0 + (static_cast<double>(j) + 0.5) * h - vc;
          const double rem = r2 - dv * dv;
          if (rem < 0.0) continue;
          const double hw = std::sqrt(rem);
          const auto [c0, c1] = cell_range(uc - hw, uc + hw, u0, ih, nu);
          double* dep = depth_.data() + j * nu;
          std::int32_t* own = owner_.data() + j * nu;
          for (std::int64_t c = c0; c <= c1; ++c) {
            if (near > dep[c]) continue;  // cheap reject before the square root
            const double du = u0 + (static_cast<double>(c) + 0.5) * h - uc;
            const double d = wc - std::sqrt(std::max(rem - du * du, 0.0));
            if (d < dep[c] || (d == dep[c] && id < own[c])) {
              dep[c] = d;
              own[c] = id;
              written |= std::uint64_t{1}
                         << std::min<std::size_t>(static_cast<std::size_t>(c) / kTile - t0, 63);
            }
          }
        }
        for (std::size_t t = t0; t <= t1 && written != 0; ++t) {
          if ((written >> std::min<std::size_t>(t - t0, 63)) & 1) refresh(t);
        }
      }
    }
  });
}

void ShiningLamp::shade_cutter_contact(const Image& im, std::size_t n) {
  // The cutter keeps the mud off only where it touches: a ball behind it is dark when
  // its surface lies within the contact gap (a smallest grain diameter: the interstices
  // of a grain layer pressed on the cutter) of where the ray leaves the cutter, and lit
  // through a wider gap (mud fills the clearance under the body and the room under the
  // raked face). The cutter itself is wetted where it is the nearest surface.
  const std::size_t npix = im.npix;
  occluder_pixels_ = 0;
  const double gap = 2.0 * im.h / kDefaultPixelFraction;
  if (!tris_.empty()) {
    for (std::size_t p = 0; p < npix; ++p) {
      if (!(cutter_near_[p] <= depth_[p])) continue;  // no cutter here, or a ball in front
      ++occluder_pixels_;
      if (owner_[p] != kEmpty && depth_[p] - cutter_far_[p] < gap) owner_[p] = kOpaque;
    }
  }
  // Integer counts: exact, so the sum order cannot change them.
  count_.assign(n, 0);
  for (const std::int32_t o : owner_) {
    if (o >= 0 && o != kEmpty) ++count_[static_cast<std::size_t>(o)];
  }
}

// --- the body ------------------------------------------------------------------------

void confine_largest_fragment(Confinement& method, const std::vector<Vec3>& x,
                              const std::vector<double>& r,
                              const std::vector<std::uint32_t>& fragment, const Occluder& opaque,
                              std::vector<Vec3>& force) {
  if (fragment.size() != x.size() || r.size() != x.size())
    throw std::invalid_argument("confinement: positions, radii and fragments differ in size");
  std::vector<std::uint32_t> size(x.size(), 0);
  for (std::uint32_t f : fragment) ++size.at(f);
  // Ties go to the lower label, so the choice does not depend on anything but the balls.
  const auto body =
      static_cast<std::uint32_t>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<std::uint32_t> members;
  for (std::uint32_t i = 0; i < fragment.size(); ++i)
    if (fragment[i] == body) members.push_back(i);
  std::vector<Vec3> xb(members.size());
  std::vector<double> rb(members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    xb[k] = x[members[k]];
    rb[k] = r[members[k]];
  }
  std::vector<Vec3> fb;
  method.compute(xb, rb, opaque, fb);
  force.assign(x.size(), Vec3::Zero());
  for (std::size_t k = 0; k < members.size(); ++k) force[members[k]] = fb[k];
}

void detach_from_fragments(std::vector<std::uint32_t>& fragment, const std::vector<char>& loose) {
  if (loose.size() != fragment.size())
    throw std::invalid_argument("detach_from_fragments: fragments and marks differ in size");
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> relabel(fragment.size(), kNone);
  for (std::uint32_t i = 0; i < fragment.size(); ++i) {
    if (loose[i]) {
      fragment[i] = i;
      continue;
    }
    std::uint32_t& to = relabel.at(fragment[i]);
    if (to == kNone) to = i;  // ascending i: the smallest member left
    fragment[i] = to;
  }
}

// --- SpanningChain --------------------------------------------------------------------

SpanningChain::SpanningChain(double pressure, double x_left, double x_right, double thickness)
    : pressure_(pressure), x_left_(x_left), x_right_(x_right), thickness_(thickness) {}

void SpanningChain::compute(const std::vector<Vec3>& x, const std::vector<double>& r,
                            const Occluder& opaque, std::vector<Vec3>& force) {
  if (x.size() != r.size()) throw std::invalid_argument("SpanningChain: x and r sizes differ");
  if (!(x_right_ > x_left_)) throw std::invalid_argument("SpanningChain: x_right <= x_left");
  force.assign(x.size(), Vec3::Zero());
  chain_.clear();
  pieces_.clear();
  shadow_ = 0.0;
  occluder_force_ = Vec3::Zero();
  if (x.empty()) return;
  const double span = x_right_ - x_left_;
  const double target = sample_size_ > 0.0 ? sample_size_ : kDefaultSampleFraction * min_radius(r);
  const double ns_d = std::ceil(span / target);
  if (!(ns_d <= 1e8)) throw std::invalid_argument("SpanningChain: too many samples");
  const auto ns = std::max<std::int64_t>(1, static_cast<std::int64_t>(ns_d));
  const double s = span / static_cast<double>(ns);  // samples tile the span exactly

  // 1D depth buffer from above: the highest disk surface over each sample.
  std::vector<double> top(static_cast<std::size_t>(ns), -kInf);
  std::vector<std::int32_t> owner(static_cast<std::size_t>(ns), kEmpty);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xc = x[i].x(), zc = x[i].z(), r2 = r[i] * r[i];
    const auto [k0, k1] = cell_range(xc - r[i], xc + r[i], x_left_, 1.0 / s, ns);
    for (std::int64_t k = k0; k <= k1; ++k) {
      const double dx = x_left_ + (static_cast<double>(k) + 0.5) * s - xc;
      const double z = zc + std::sqrt(std::max(r2 - dx * dx, 0.0));
      const auto ks = static_cast<std::size_t>(k);
      if (z > top[ks] || (z == top[ks] && static_cast<std::int32_t>(i) < owner[ks])) {
        top[ks] = z;
        owner[ks] = static_cast<std::int32_t>(i);
      }
    }
  }
  // The cutter shadows a sample where it lies on the disks: above every disk and within
  // the contact gap (a smallest grain diameter) of the highest; through a wider gap (the
  // clearance behind the tip, the room under the raked face) the mud reaches the rock.
  // Edge-on parts cast no shadow.
  const double gap = 2.0 * target / kDefaultSampleFraction;
  std::vector<char> shadowed(static_cast<std::size_t>(ns), 0);
  for (const auto& seg : opaque.segments) {
    const Vec3& a = seg[0];
    const Vec3& b = seg[1];
    const double xa = std::min(a.x(), b.x()), xb = std::max(a.x(), b.x());
    if (!(xb > xa)) continue;
    const auto [k0, k1] = cell_range(xa, xb, x_left_, 1.0 / s, ns);
    for (std::int64_t k = k0; k <= k1; ++k) {
      const double xs = x_left_ + (static_cast<double>(k) + 0.5) * s;
      const double z = a.z() + (b.z() - a.z()) * (xs - a.x()) / (b.x() - a.x());
      const auto ks = static_cast<std::size_t>(k);
      if (z >= top[ks] && z - top[ks] < gap) shadowed[ks] = 1;
    }
  }

  // Walk the samples: shadowed runs split the chain; empty samples are bridged.
  std::vector<std::int32_t> piece_of(x.size(), -1);  // last piece a particle joined
  Piece current;
  current.x_begin = x_left_;
  bool open = true;
  for (std::int64_t k = 0; k < ns; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const double x_cell = x_left_ + static_cast<double>(k) * s;
    if (shadowed[ks]) {
      shadow_ += s;
      if (open) {
        current.x_end = x_cell;
        if (!current.particles.empty()) pieces_.push_back(std::move(current));
        current = Piece{};
        open = false;
      }
      continue;
    }
    if (!open) {
      current.x_begin = x_cell;
      open = true;
    }
    const std::int32_t o = owner[ks];
    if (o == kEmpty) continue;
    const auto piece = static_cast<std::int32_t>(pieces_.size());
    if (piece_of[static_cast<std::size_t>(o)] != piece) {
      piece_of[static_cast<std::size_t>(o)] = piece;
      current.particles.push_back(static_cast<std::uint32_t>(o));
    }
  }
  if (open) {
    current.x_end = x_right_;
    if (!current.particles.empty()) pieces_.push_back(std::move(current));
  }

  // Membrane nodes are the centres, clamped into the piece so that no end segment has a
  // negative length; each piece then carries exactly p t (x_end - x_begin) downward.
  const double pt = pressure_ * thickness_;
  for (Piece& pc : pieces_) {
    std::sort(pc.particles.begin(), pc.particles.end(), [&](std::uint32_t a, std::uint32_t b) {
      return x[a].x() < x[b].x() || (x[a].x() == x[b].x() && a < b);
    });
    auto node_x = [&](std::uint32_t i) { return std::clamp(x[i].x(), pc.x_begin, pc.x_end); };
    const std::uint32_t first = pc.particles.front(), last = pc.particles.back();
    force[first].z() -= pt * (node_x(first) - pc.x_begin);
    force[last].z() -= pt * (pc.x_end - node_x(last));
    for (std::size_t k = 0; k + 1 < pc.particles.size(); ++k) {
      const std::uint32_t i = pc.particles[k], j = pc.particles[k + 1];
      chain_.emplace_back(i, j);
      const double dx = node_x(j) - node_x(i), dz = x[j].z() - x[i].z();
      // L * n with n = (t_z, 0, -t_x): into the rock for a chain running along +x.
      const Vec3 half = 0.5 * pt * Vec3(dz, 0.0, -dx);
      force[i] += half;
      force[j] += half;
    }
  }
  for (std::size_t k = 0; k + 1 < pieces_.size(); ++k)
    if (pieces_[k].x_end < pieces_[k + 1].x_begin)  // a shadow between them: the cutter
      occluder_force_.x() +=
          pt * (x[pieces_[k + 1].particles.front()].z() - x[pieces_[k].particles.back()].z());
}

}  // namespace rockcut
