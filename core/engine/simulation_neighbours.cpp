// Simulation, the neighbour search: the cell grid, the contact and wall candidate lists
// rebuilt when a ball has moved past its skin, and each ball's allowance until then.
#include <fmt/format.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <mutex>
#include <numeric>

#include "core/engine/bond_lanes.h"
#include "core/engine/lane_transpose.h"
#include "core/engine/simulation.h"
#include "core/engine/simulation_internal.h"

namespace rockcut {

// The cells of a neighbour rebuild: half the largest cut-off wide at least, balls
// listed cell by cell.
struct NeighbourGrid {
  Vec3 lo = Vec3::Zero();
  int dims[3] = {1, 1, 1};
  double inv[3] = {1.0, 1.0, 1.0}, width[3] = {1.0, 1.0, 1.0};
  std::vector<std::uint32_t> cell_start, cell_balls;
  // Centre and radius of each of cell_balls, in the same order: a scan reads its
  // cells' balls as one run of memory.
  struct Ball {
    double x, y, z, r;
  };
  std::vector<Ball> balls;
  std::vector<double> cell_rmax;  // the largest ball of each cell
  std::vector<double> near_rmax;  // the largest ball within two cells of each cell

  // near_rmax from cell_rmax: a 5-wide running maximum along each axis in turn.
  void find_near_rmax() {
    near_rmax = cell_rmax;
    for (int a = 0; a < 3; ++a) {
      if (dims[a] == 1) continue;
      const std::vector<double> in = near_rmax;
      const std::size_t stride = a == 0 ? 1 : a == 1 ? dims[0] : std::size_t(dims[0]) * dims[1];
      for (int z = 0; z < dims[2]; ++z)
        for (int y = 0; y < dims[1]; ++y)
          for (int x = 0; x < dims[0]; ++x) {
            const int at = a == 0 ? x : a == 1 ? y : z;
            const std::size_t c = index(x, y, z);
            double m = 0.0;
            for (int d = std::max(0, at - 2) - at; d <= std::min(dims[a] - 1, at + 2) - at; ++d)
              m = std::max(m,
                           in[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) +
                                                       d * static_cast<std::ptrdiff_t>(stride))]);
            near_rmax[c] = m;
          }
    }
  }

  int cell_of(const Vec3& x, int a) const { return cell_at(x[a], a); }
  std::size_t cell_index_of(const Vec3& x) const {
    return index(cell_of(x, 0), cell_of(x, 1), cell_of(x, 2));
  }
  int cell_at(double coordinate, int a) const {
    // Clamped before the conversion: a flat extent makes inv huge, and a double beyond
    // int's range has no int value.
    const double c = (coordinate - lo[a]) * inv[a];
    return c <= 0.0 ? 0 : c >= dims[a] - 1 ? dims[a] - 1 : static_cast<int>(c);
  }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims[1] + y) * dims[0] + x;
  }
  // Gap from x to cell c along axis a (0 inside it).
  double gap(const Vec3& x, int a, int c) const {
    const double c_lo = lo[a] + c * width[a];
    return std::max({0.0, c_lo - x[a], x[a] - (c_lo + width[a])});
  }
  // How far from x a ball's centre can be and still lie outside the cells within
  // `depth` of x's: the distance to the nearest cell beyond them (no balls lie off the
  // grid).
  double scanned_reach(const Vec3& x, int depth = 2) const {
    double reach = std::numeric_limits<double>::max();
    for (int a = 0; a < 3; ++a) {
      const int c = cell_of(x, a);
      if (c - depth > 0) reach = std::min(reach, x[a] - (lo[a] + (c - depth) * width[a]));
      if (c + depth < dims[a] - 1)
        reach = std::min(reach, lo[a] + (c + depth + 1) * width[a] - x[a]);
    }
    return reach;
  }
  // visit(c, g2) for each cell within `depth` of x's own along every axis whose squared
  // gap g2 to x is below reach squared.
  template <class Visit>
  void for_cells_near(const Vec3& x, double reach, Visit&& visit, int depth = 2) const {
    const double reach2 = reach * reach * (1.0 + 1e-9);
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      const int c = cell_of(x, a);
      from[a] = std::max(c - depth, cell_at(x[a] - reach, a));
      to[a] = std::min(c + depth, cell_at(x[a] + reach, a));
    }
    for (int z = from[2]; z <= to[2]; ++z) {
      const double gz = gap(x, 2, z);
      if (gz * gz >= reach2) continue;
      for (int y = from[1]; y <= to[1]; ++y) {
        const double gy = gap(x, 1, y);
        const double gzy2 = gz * gz + gy * gy;
        if (gzy2 >= reach2) continue;
        for (int xc = from[0]; xc <= to[0]; ++xc) {
          const double gx = gap(x, 0, xc);
          const double g2 = gzy2 + gx * gx;
          if (g2 < reach2) visit(index(xc, y, z), g2);
        }
      }
    }
  }
};

template <class Dim>
void Simulation<Dim>::rebuild_lists() {
  ++rebuilds_;
  refresh_bond_partners();
  NeighbourGrid grid;
  double rmax = 0.0;
  if (!build_grid(grid, rmax)) {  // no balls: no lists
    contacts_.clear();
    wall_contacts_.clear();
    wall_contact_start_.assign(1, 0);
    wall_balls_.clear();
    build_gather();
    return;
  }
  find_ball_pairs(grid, rmax);
  const std::vector<WallBoxes> wall_boxes = active_wall_boxes(walls_);
  find_wall_contacts(wall_boxes);

  x_at_build_ = p_.x;
  wall_disp_at_build_.clear();
  for (const Wall& w : walls_.walls()) wall_disp_at_build_.push_back(w.displacement);
  update_timestep();
  set_move_allowances(grid, rmax, wall_boxes);
  select_bond_lanes();
  build_gather();
  rebuild_needed_ = false;
}

// The bond blocks of the lanes, when bonds were added or broke, and each ball's sorted
// bond partners (a bonded pair is no contact candidate).
template <class Dim>
void Simulation<Dim>::refresh_bond_partners() {
  const std::size_t n = p_.size();
  if (bond_blocks_stale_) {
    lane_bond_.resize(bonds_.size());
    std::iota(lane_bond_.begin(), lane_bond_.end(), 0u);
    build_bond_blocks();
  }
  if (bond_partners_dirty_ || bond_partner_start_.size() != n + 1) {
    std::vector<std::uint32_t> count(n + 1, 0);
    for (const BondedPair& b : bonds_) {
      ++count[b.i + 1];
      ++count[b.j + 1];
    }
    std::partial_sum(count.begin(), count.end(), count.begin());
    bond_partner_start_ = count;
    bond_partners_.assign(bonds_.size() * 2, 0);
    std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
    for (const BondedPair& b : bonds_) {
      bond_partners_[fill[b.i]++] = b.j;
      bond_partners_[fill[b.j]++] = b.i;
    }
    for (std::size_t i = 0; i < n; ++i)
      std::sort(bond_partners_.begin() + bond_partner_start_[i],
                bond_partners_.begin() + bond_partner_start_[i + 1]);
    bond_partners_dirty_ = false;
  }
}

// The cell grid over the balls that take part (frozen debris does not); false when there
// are no balls. Sets the skin and gives back the largest radius.
template <class Dim>
bool Simulation<Dim>::build_grid(NeighbourGrid& grid, double& rmax) {
  const std::size_t n = p_.size();
  double rmin = std::numeric_limits<double>::max();
  rmax = 0.0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    rmin = std::min(rmin, p_.radius[i]);
    rmax = std::max(rmax, p_.radius[i]);
    if (p_.frozen[i]) continue;  // escaped debris takes no part in contacts
    lo = lo.cwiseMin(p_.x[i]);
    hi = hi.cwiseMax(p_.x[i]);
  }
  if (!(lo.x() <= hi.x())) lo = hi = Vec3::Zero();
  if (n == 0) return false;
  skin_ = params_.skin > 0.0 ? params_.skin : 0.25 * rmin;
  // Cells half the largest cut-off, scanned two deep, and only those whose gap to this
  // ball is below its radius + the cell's largest radius + skin: a fine ball among
  // fine ones scans a fraction of what 27 cells sized by the coarse zone cover.
  const double cell = 0.5 * (2.0 * rmax + skin_);
  grid.lo = lo;
  int* dims = grid.dims;
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    // floor, not floor + 1: every cell must be at least half the largest cut-off wide,
    // or a pair within it can sit three cells apart and be missed.
    dims[a] = std::max(1, static_cast<int>(std::min(extent / cell, 2000.0)));
  }
  if constexpr (Dim::kDim == 2) dims[1] = 1;
  // Cap the grid for scattered balls; blow-up detection catches the runaways.
  while (static_cast<double>(dims[0]) * dims[1] * dims[2] > 8.0 * static_cast<double>(n) + 64)
    for (int a = 0; a < 3; ++a) dims[a] = std::max(1, dims[a] / 2);
  for (int a = 0; a < 3; ++a) {
    grid.inv[a] = dims[a] / (hi[a] - lo[a] + 1e-300);
    grid.width[a] = 1.0 / grid.inv[a];
  }
  const std::size_t ncells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  grid.cell_start.assign(ncells + 1, 0);
  grid.cell_balls.resize(n);
  std::vector<std::uint32_t> cell_index(n);
  constexpr std::uint32_t kNoCell = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.frozen[i]) {
      cell_index[i] = kNoCell;
      continue;
    }
    const Vec3& x = p_.x[i];
    const std::size_t c = grid.cell_index_of(x);
    cell_index[i] = static_cast<std::uint32_t>(c);
    ++grid.cell_start[c + 1];
  }
  std::partial_sum(grid.cell_start.begin(), grid.cell_start.end(), grid.cell_start.begin());
  grid.cell_rmax.assign(ncells, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (cell_index[i] != kNoCell)
      grid.cell_rmax[cell_index[i]] = std::max(grid.cell_rmax[cell_index[i]], p_.radius[i]);
  {
    std::vector<std::uint32_t> fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (cell_index[i] != kNoCell)
        grid.cell_balls[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
  }
  grid.find_near_rmax();
  grid.balls.resize(grid.cell_start[ncells]);
  for (std::size_t k = 0; k < grid.balls.size(); ++k) {
    const std::uint32_t j = grid.cell_balls[k];
    grid.balls[k] = {p_.x[j].x(), p_.x[j].y(), p_.x[j].z(), p_.radius[j]};
  }
  return true;
}

// The ball-ball candidate pairs within the skin (and a fast ball's reach), laid out in
// ball order, sorted by partner, with the shear history of the pairs that were there.
template <class Dim>
void Simulation<Dim>::find_ball_pairs(const NeighbourGrid& grid, double rmax) {
  const std::size_t n = p_.size();
  // Scan the neighbour cells of ball i; j > i only, bonded pairs excluded. Raw
  // pointers, so that emitting a pair does not make the compiler reload them.
  const std::uint32_t* cell_balls = grid.cell_balls.data();
  const NeighbourGrid::Ball* cell_ball = grid.balls.data();
  const std::uint32_t* cell_start = grid.cell_start.data();
  const double* cell_rmax = grid.cell_rmax.data();
  auto for_neighbours = [&](std::uint32_t i, auto&& emit) {
    if (p_.frozen[i]) return;
    const Vec3 xi = p_.x[i];
    const double ri = p_.radius[i], skin = skin_;
    // Every partner lies within two cells, so no farther than the largest ball there.
    const std::size_t own = grid.cell_index_of(xi);
    grid.for_cells_near(xi, ri + grid.near_rmax[own] + skin, [&](std::size_t c, double g2) {
      const double cell_reach = ri + cell_rmax[c] + skin;
      if (g2 >= cell_reach * cell_reach * (1.0 + 1e-9)) return;
      // A cell lists its balls in index order: those after i are a suffix.
      const std::uint32_t end = cell_start[c + 1];
      for (std::uint32_t k = static_cast<std::uint32_t>(
               std::upper_bound(cell_balls + cell_start[c], cell_balls + end, i) - cell_balls);
           k < end; ++k) {
        const NeighbourGrid::Ball& b = cell_ball[k];
        const double cut = ri + b.r + skin;
        if ((Vec3(b.x, b.y, b.z) - xi).squaredNorm() >= cut * cut) continue;
        const std::uint32_t j = cell_balls[k];
        if (!bonded(i, j)) emit(j);
      }
    });
  };

  // One scan: each fixed block of balls collects its pairs, then they are laid out
  // in ball order, sorted by partner, with the shear history carried over.
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<ContactPair>> found(blocks);
  std::vector<std::uint32_t> count(n + 1, 0);
  arena_->execute([&] {
    parallel_range(blocks, 1, [&](std::size_t b) {
      std::vector<ContactPair>& out = found[b];
      for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
        const std::size_t first = out.size();
        for_neighbours(static_cast<std::uint32_t>(i), [&](std::uint32_t j) {
          out.push_back(ContactPair{static_cast<std::uint32_t>(i), j, Vec3::Zero()});
        });
        count[i + 1] = static_cast<std::uint32_t>(out.size() - first);
      }
    });
  });
  add_fast_ball_pairs(grid, rmax, found, count, kBlock);
  std::partial_sum(count.begin(), count.end(), count.begin());

  // Old contacts by first ball, to carry their shear history over.
  std::vector<ContactPair> old = std::move(contacts_);
  std::vector<std::uint32_t> old_start(n + 1, 0);
  for (const ContactPair& c : old)
    if (c.i < n) ++old_start[c.i + 1];
  std::partial_sum(old_start.begin(), old_start.end(), old_start.begin());

  contacts_.assign(count[n], ContactPair{});
  arena_->execute([&] {
    parallel_range(blocks, 1, [&](std::size_t b) {
      const std::size_t i0 = b * kBlock, i1 = std::min(n, (b + 1) * kBlock);
      std::copy(found[b].begin(), found[b].end(), contacts_.begin() + count[i0]);
      for (std::size_t i = i0; i < i1; ++i) {
        const auto first = contacts_.begin() + count[i], last = contacts_.begin() + count[i + 1];
        std::sort(first, last,
                  [](const ContactPair& a, const ContactPair& c) { return a.j < c.j; });
        std::uint32_t o = old_start[i];
        for (auto it = first; it != last; ++it) {
          while (o < old_start[i + 1] && old[o].j < it->j) ++o;
          if (o < old_start[i + 1] && old[o].j == it->j) it->shear = old[o].shear;
        }
      }
    });
  });
}

// A ball that would travel a quarter skin in mover_lookahead_steps steps has its lists
// reach further: one more skin plus that travel, as far as the cells it scans allow. It
// then may move that much further before it asks for a rebuild; in a cut, one grain
// thrown off the cutter at 10-50 m/s otherwise renewed every list every 50 steps. The
// pairs beyond the skin join the blocks of the scan above (the larger reach of the two
// balls lists a pair; the ball of that reach finds it, once). They are candidates, not
// stiffness: update_timestep counts the pairs within the skin only, as before.
// Cells a fast ball scans out from its own: two more than every ball, for room to reach.
constexpr int kFastBallDepth = 4;

template <class Dim>
void Simulation<Dim>::add_fast_ball_pairs(const NeighbourGrid& grid, double rmax,
                                          std::vector<std::vector<ContactPair>>& found,
                                          std::vector<std::uint32_t>& count, std::size_t block) {
  const std::size_t n = p_.size();
  reach_extra_.assign(n, 0.0);
  const double lookahead = params_.mover_lookahead_steps * dt_;
  if (!(lookahead > 0.0)) return;
  std::vector<std::uint32_t> fast;
  for (std::size_t i = 0; i < n; ++i) {
    const double travel = p_.v[i].norm() * lookahead;
    if (p_.frozen[i] || !(travel > 0.25 * skin_)) continue;
    // Pairs out to this reach all lie in the cells its scan visits.
    const double room = grid.scanned_reach(p_.x[i], kFastBallDepth) - p_.radius[i] - rmax - skin_;
    reach_extra_[i] = std::max(0.0, std::min(skin_ + travel, room));
    if (reach_extra_[i] > 0.0) fast.push_back(static_cast<std::uint32_t>(i));
  }
  if (fast.empty()) return;
  std::vector<std::vector<ContactPair>> beyond(fast.size());
  arena_->execute([&] {
    parallel_range(fast.size(), 4, [&](std::size_t k) {
      const std::uint32_t i = fast[k];
      const Vec3 xi = p_.x[i];
      const double ri = p_.radius[i], ei = reach_extra_[i];
      grid.for_cells_near(
          xi, ri + rmax + skin_ + ei,
          [&](std::size_t c, double g2) {
            const double cell_reach = ri + grid.cell_rmax[c] + skin_ + ei;
            if (g2 >= cell_reach * cell_reach * (1.0 + 1e-9)) return;
            for (std::uint32_t e = grid.cell_start[c]; e < grid.cell_start[c + 1]; ++e) {
              const std::uint32_t j = grid.cell_balls[e];
              const double ej = reach_extra_[j];
              if (j == i || ej > ei || (ej == ei && j < i)) continue;  // j's own scan lists it
              const NeighbourGrid::Ball& b = grid.balls[e];
              const double cut = ri + b.r + skin_, reach = cut + ei;
              const double d2 = (Vec3(b.x, b.y, b.z) - xi).squaredNorm();
              if (d2 < cut * cut || d2 >= reach * reach || bonded(i, j)) continue;
              beyond[k].push_back(ContactPair{std::min(i, j), std::max(i, j), Vec3::Zero()});
            }
          },
          kFastBallDepth);
    });
  });
  std::vector<ContactPair> extra;
  for (const auto& v : beyond) extra.insert(extra.end(), v.begin(), v.end());
  std::sort(extra.begin(), extra.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  // Each block's pairs stay in ball order: merged, a ball's pairs beyond its skin after
  // the others (the layout sorts each ball's pairs by partner).
  for (auto at = extra.begin(); at != extra.end();) {
    const std::size_t b = at->i / block;
    const auto end =
        std::find_if(at, extra.end(), [&](const ContactPair& c) { return c.i / block != b; });
    std::vector<ContactPair> merged;
    merged.reserve(found[b].size() + static_cast<std::size_t>(end - at));
    std::merge(found[b].begin(), found[b].end(), at, end, std::back_inserter(merged),
               [](const ContactPair& x, const ContactPair& y) { return x.i < y.i; });
    found[b] = std::move(merged);
    for (; at != end; ++at) ++count[at->i + 1];
  }
}

// Ball-wall candidates within the skin, with their shear history carried over by
// (ball, face). A box around each triangle or segment, and one around each wall made
// of them, lets almost every ball skip a cutter mesh with a few comparisons: the
// closest-point search over every face was most of a rebuild while cutting.

template <class Dim>
void Simulation<Dim>::set_move_allowances(const NeighbourGrid& grid, double rmax,
                                          const std::vector<WallBoxes>& walls) {
  const std::size_t n = p_.size();
  move_allowance2_.assign(n, 0.25 * skin_ * skin_);
  // Only a ball that would use up the skin within this many steps is worth the search.
  constexpr double kSteps = 100.0;
  const double fast = 0.5 * skin_ / (kSteps * dt_);
  std::vector<std::uint32_t> movers;
  for (std::size_t i = 0; i < n; ++i)
    if (!p_.frozen[i] && (p_.v[i].squaredNorm() > fast * fast || reach_extra_[i] > 0.0))
      movers.push_back(static_cast<std::uint32_t>(i));
  if (movers.empty()) return;
  // Fast balls look as deep as their lists may reach (add_fast_ball_pairs).
  const int depth = params_.mover_lookahead_steps > 0.0 ? kFastBallDepth : 2;
  arena_->execute([&] {
    parallel_range(movers.size(), 8, [&](std::size_t k) {
      const std::uint32_t i = movers[k];
      const Vec3& xi = p_.x[i];
      const double ri = p_.radius[i];
      // Balls beyond the cells scanned are at least this far.
      double clear = grid.scanned_reach(xi, depth) - ri - rmax;
      const double rnear = depth == 2 ? grid.near_rmax[grid.cell_index_of(xi)] : rmax;
      grid.for_cells_near(
          xi, ri + clear + rnear,
          [&](std::size_t c, double g2) {
            if (std::sqrt(g2) - ri - grid.cell_rmax[c] >= clear) return;
            for (std::uint32_t e = grid.cell_start[c]; e < grid.cell_start[c + 1]; ++e) {
              const std::uint32_t j = grid.cell_balls[e];
              if (j == i || bonded(i, j)) continue;
              const NeighbourGrid::Ball& b = grid.balls[e];
              const double cut = ri + b.r + skin_ + std::max(reach_extra_[i], reach_extra_[j]);
              const double d2 = (Vec3(b.x, b.y, b.z) - xi).squaredNorm();
              if (d2 < cut * cut) continue;  // on the list
              clear = std::min(clear, std::sqrt(d2) - ri - b.r);
            }
          },
          depth);
      for (const WallBoxes& w : walls) {
        if (w.box.excludes(xi, ri + clear)) continue;
        for (const auto& [fi, box] : w.faces) {
          if (box.excludes(xi, ri + clear)) continue;
          const WallFace& f = walls_.faces()[static_cast<std::size_t>(fi)];
          const FaceDistance d = face_distance(f, xi);
          if (wall_candidate(f, d, ri + skin_ + reach_extra_[i])) continue;
          clear = std::min(clear, std::abs(d.distance) - ri);
        }
      }
      clear = std::max(clear, skin_);  // what every gap off the lists is at least
      move_allowance2_[i] = 0.25 * clear * clear;
    });
  });
}

template void Simulation<Space3D>::rebuild_lists();
template void Simulation<Space3D>::refresh_bond_partners();
template bool Simulation<Space3D>::build_grid(NeighbourGrid& grid, double& rmax);
template void Simulation<Space3D>::find_ball_pairs(const NeighbourGrid& grid, double rmax);
template void Simulation<Space3D>::add_fast_ball_pairs(const NeighbourGrid& grid, double rmax,
                                                       std::vector<std::vector<ContactPair>>& found,
                                                       std::vector<std::uint32_t>& count,
                                                       std::size_t block);
template void Simulation<Space3D>::set_move_allowances(const NeighbourGrid& grid, double rmax,
                                                       const std::vector<WallBoxes>& walls);
template void Simulation<Plane2D>::rebuild_lists();
template void Simulation<Plane2D>::refresh_bond_partners();
template bool Simulation<Plane2D>::build_grid(NeighbourGrid& grid, double& rmax);
template void Simulation<Plane2D>::find_ball_pairs(const NeighbourGrid& grid, double rmax);
template void Simulation<Plane2D>::add_fast_ball_pairs(const NeighbourGrid& grid, double rmax,
                                                       std::vector<std::vector<ContactPair>>& found,
                                                       std::vector<std::uint32_t>& count,
                                                       std::size_t block);
template void Simulation<Plane2D>::set_move_allowances(const NeighbourGrid& grid, double rmax,
                                                       const std::vector<WallBoxes>& walls);

}  // namespace rockcut
