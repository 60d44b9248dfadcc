// SPDX-License-Identifier: MIT
// A uniform grid of each wall's triangles, in the wall's own frame (its placement at t = 0),
// built once: the candidate scan of a rebuild visits the triangles of a few cells instead of
// every triangle of a wall whose box an element is near (an imported hull can have 1e5).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "icedem/core/macros.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::detail {

/// One wall's grid: cells of side `cell` from `origin` (its reference box's low corner), `dims`
/// of them per axis; the triangles of cell c (global ids, ascending) are
/// cell_triangles[cell_begin[first_cell + c] .. cell_begin[first_cell + c + 1]). dims.x = 0: the
/// wall has no grid (too few triangles to gain from one) and is scanned whole.
template <class T>
struct WallGridInfo {
  math::Vec3<T> origin{};
  T cell = 0;  ///< m
  unsigned dims[3] = {0, 0, 0};
  unsigned first_cell = 0;
};

/// The most cells a query visits: the grid's cell is at least twice the largest reach (radius
/// plus skin), so a query box spans at most two cells per axis.
inline constexpr unsigned max_query_cells = 8;

/// Walls with fewer triangles are scanned whole: the grid's query costs about as much.
inline constexpr std::size_t min_grid_triangles = 64;

/// Grids of every wall, concatenated (host).
template <class T>
struct WallGrids {
  std::vector<WallGridInfo<T>> info;
  std::vector<unsigned> cell_begin{0u};
  std::vector<unsigned> cell_triangles;
};

/// Builds the grids of the walls whose triangles (reference placement) lie in [first[w],
/// first[w + 1]) of `reference`, for queries of reach up to max_reach (m). The cell is the
/// larger of 2 max_reach and the mean triangle size (square root of the mean of the longest
/// edge squared), and grows until the grid has at most 4 cells per triangle.
template <class T>
WallGrids<T> build_wall_grids(const std::vector<Triangle<T>>& reference, const std::vector<unsigned>& first,
                              T max_reach) {
  WallGrids<T> g;
  const std::size_t nw = first.size() - 1;
  for (std::size_t w = 0; w < nw; ++w) {
    WallGridInfo<T> info;
    info.first_cell = static_cast<unsigned>(g.cell_begin.size() - 1);
    const std::size_t n = first[w + 1] - first[w];
    if (n < min_grid_triangles) {
      g.info.push_back(info);
      continue;
    }
    math::Vec3<T> lo = reference[first[w]].a, hi = lo;
    double edge2 = 0;
    for (std::size_t k = first[w]; k < first[w + 1]; ++k) {
      const Triangle<T>& t = reference[k];
      const math::Vec3<T> corners[3] = {t.a, t.b, t.c};
      for (const math::Vec3<T>& p : corners) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      edge2 += double(std::max({math::norm2(t.b - t.a), math::norm2(t.c - t.b), math::norm2(t.a - t.c)}));
    }
    T cell = std::max(T(2) * max_reach, T(std::sqrt(edge2 / double(n))));
    const math::Vec3<T> size = hi - lo;
    auto count = [&](T c, int axis) {
      const T extent = axis == 0 ? size.x : axis == 1 ? size.y : size.z;
      return static_cast<unsigned>(std::floor(extent / c)) + 1u;
    };
    while (double(count(cell, 0)) * count(cell, 1) * count(cell, 2) > 4.0 * double(n)) cell *= T(1.25);
    info.origin = lo;
    info.cell = cell;
    for (int a = 0; a < 3; ++a) info.dims[a] = count(cell, a);
    const std::size_t cells = std::size_t(info.dims[0]) * info.dims[1] * info.dims[2];
    // Each triangle goes into every cell its box overlaps (the box widened by a thousandth of a
    // cell, for the round-off of a query's transform into the wall's frame).
    std::vector<std::vector<unsigned>> lists(cells);
    const T pad = cell * T(1e-3);
    auto index = [&](T v, T o, unsigned d) {
      const T q = std::floor((v - o) / cell);
      return static_cast<unsigned>(std::clamp(q, T(0), T(d - 1)));
    };
    for (std::size_t k = first[w]; k < first[w + 1]; ++k) {
      const Triangle<T>& t = reference[k];
      const math::Vec3<T> tlo{std::min({t.a.x, t.b.x, t.c.x}) - pad, std::min({t.a.y, t.b.y, t.c.y}) - pad,
                              std::min({t.a.z, t.b.z, t.c.z}) - pad};
      const math::Vec3<T> thi{std::max({t.a.x, t.b.x, t.c.x}) + pad, std::max({t.a.y, t.b.y, t.c.y}) + pad,
                              std::max({t.a.z, t.b.z, t.c.z}) + pad};
      for (unsigned iz = index(tlo.z, lo.z, info.dims[2]); iz <= index(thi.z, lo.z, info.dims[2]); ++iz)
        for (unsigned iy = index(tlo.y, lo.y, info.dims[1]); iy <= index(thi.y, lo.y, info.dims[1]); ++iy)
          for (unsigned ix = index(tlo.x, lo.x, info.dims[0]); ix <= index(thi.x, lo.x, info.dims[0]); ++ix)
            lists[(std::size_t(iz) * info.dims[1] + iy) * info.dims[0] + ix].push_back(static_cast<unsigned>(k));
    }
    for (const auto& l : lists) {  // ascending already: triangles were visited in order
      g.cell_triangles.insert(g.cell_triangles.end(), l.begin(), l.end());
      g.cell_begin.push_back(static_cast<unsigned>(g.cell_triangles.size()));
    }
    g.info.push_back(info);
  }
  return g;
}

/// Calls visit(k) for every triangle k of the wall's grid cells that the box of half side
/// `reach` about the reference-frame point q overlaps, each once and in ascending order (the
/// order of a scan of the whole wall). Returns false, visiting nothing, when the box spans more
/// than max_query_cells cells (a reach above the one the grid was built for).
template <class T, class Visit>
ICEDEM_HD bool visit_grid_triangles(const WallGridInfo<T>& g, const unsigned* cell_begin,
                                    const unsigned* cell_triangles, const math::Vec3<T>& q, T reach, Visit&& visit) {
  unsigned lo[3], hi[3];
  const T qa[3] = {q.x, q.y, q.z}, oa[3] = {g.origin.x, g.origin.y, g.origin.z};
  for (int a = 0; a < 3; ++a) {
    const T l = (qa[a] - reach - oa[a]) / g.cell, h = (qa[a] + reach - oa[a]) / g.cell;
    if (h < T(0) || l >= T(g.dims[a])) return true;  // the box misses the grid: no triangle near
    lo[a] = l < T(0) ? 0u : static_cast<unsigned>(l);
    hi[a] = h >= T(g.dims[a]) ? g.dims[a] - 1 : static_cast<unsigned>(h);
  }
  const unsigned cells = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
  if (cells > max_query_cells) return false;
  unsigned cursor[max_query_cells], end[max_query_cells];
  unsigned m = 0;
  for (unsigned iz = lo[2]; iz <= hi[2]; ++iz)
    for (unsigned iy = lo[1]; iy <= hi[1]; ++iy)
      for (unsigned ix = lo[0]; ix <= hi[0]; ++ix) {
        const unsigned c = g.first_cell + (iz * g.dims[1] + iy) * g.dims[0] + ix;
        cursor[m] = cell_begin[c];
        end[m] = cell_begin[c + 1];
        ++m;
      }
  // Merge of the cells' ascending lists, each triangle once.
  for (;;) {
    unsigned next = ~0u;
    for (unsigned s = 0; s < m; ++s)
      if (cursor[s] < end[s] && cell_triangles[cursor[s]] < next) next = cell_triangles[cursor[s]];
    if (next == ~0u) return true;
    visit(next);
    for (unsigned s = 0; s < m; ++s)
      if (cursor[s] < end[s] && cell_triangles[cursor[s]] == next) ++cursor[s];
  }
}

}  // namespace icedem::detail
