// SPDX-License-Identifier: MIT
// Broad phase: cell grid by sort on cell ids, half pair list in CSR rows, history carry-over.
#pragma once

#include <thrust/binary_search.h>
#include <thrust/copy.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/scan.h>
#include <thrust/sequence.h>
#include <thrust/sort.h>

#include "icedem/core/types.hpp"
#include "icedem/neighbor/cell_grid.hpp"

namespace icedem::neighbor {

/// Bonds in rows by their lower end (bond ids offset[i] .. offset[i+1], upper ends j), whose
/// pairs the contact list leaves out; offset null when there are no bonds.
struct BondRows {
  const PairIndex* offset = nullptr;
  const Index* j = nullptr;
};

namespace detail {

/// Flag bit of an element that has left the domain (engine/flags.hpp, detail::retired): it
/// sorts after every cell, so no cell range holds it and no pair names it.
inline constexpr unsigned char retired_flag = 16;

template <class T>
struct CellKeys {
  const math::Vec3<T>* x;
  const unsigned char* flags;  // null: every element takes part
  CellGrid<T> grid;
  CellId past_last;  // the key of no cell: grid.cells()
  CellId* key;
  Index* value;
  ICEDEM_HD void operator()(Index k) const {
    key[k] = flags && (flags[k] & retired_flag) ? past_last : grid.id(x[k]);
    value[k] = k;
  }
};

/// Visits every j > i within ri + rj + skin that is not bonded to i, in a fixed order (cells
/// z, y, x; then the sorted order inside a cell), and calls emit(j) for each.
template <class T>
struct PairScan {
  const math::Vec3<T>* x;
  const T* radius;
  const Index* sorted;
  const Index* cell_begin;
  const Index* cell_end;
  CellGrid<T> grid;
  T skin;
  BondRows bonds;
  const unsigned char* flags = nullptr;  // retired elements have no pairs

  /// Whether a bond joins i and j > i (a bond's row is its lower end; a few per element).
  ICEDEM_HD bool bonded(Index i, Index j) const {
    if (bonds.offset == nullptr) return false;
    for (PairIndex b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
      if (bonds.j[b] == j) return true;
    return false;
  }

  template <class Emit>
  ICEDEM_HD void operator()(Index i, Emit&& emit) const {
    if (flags && (flags[i] & retired_flag)) return;
    int cx, cy, cz;
    grid.coords(x[i], cx, cy, cz);
    const math::Vec3<T> xi = x[i];
    const T ri = radius[i];
    for (int iz = cz - 1; iz <= cz + 1; ++iz) {
      if (iz < 0 || iz >= grid.nz) continue;
      for (int iy = cy - 1; iy <= cy + 1; ++iy) {
        if (iy < 0 || iy >= grid.ny) continue;
        for (int ix = cx - 1; ix <= cx + 1; ++ix) {
          if (ix < 0 || ix >= grid.nx) continue;
          const CellId c = grid.id(ix, iy, iz);
          for (Index s = cell_begin[c]; s < cell_end[c]; ++s) {
            const Index j = sorted[s];
            if (j <= i) continue;
            const T cut = ri + radius[j] + skin;
            if (math::norm2(x[j] - xi) < cut * cut && !bonded(i, j)) emit(j);
          }
        }
      }
    }
  }
};

template <class T>
struct CountPairs {
  PairScan<T> scan;
  PairIndex* count;
  ICEDEM_HD void operator()(Index i) const {
    PairIndex n = 0;
    scan(i, [&](Index) { ++n; });
    count[i] = n;
  }
};

template <class T>
struct FillPairs {
  PairScan<T> scan;
  const PairIndex* offset;
  Index* pi;
  Index* pj;
  ICEDEM_HD void operator()(Index i) const {
    PairIndex p = offset[i];
    scan(i, [&](Index j) {
      pi[p] = i;
      pj[p] = j;
      ++p;
    });
  }
};

}  // namespace detail

/// Cell grid of the current positions: sorted element indices and each cell's [begin, end).
template <class Backend, class T>
struct CellIndex {
  template <class U>
  using vec = typename Backend::template vector<U>;
  vec<CellId> keys;
  vec<Index> sorted;
  vec<Index> begin, end;
  CellGrid<T> grid{};
  const unsigned char* flags = nullptr;  // of the last build

  /// Sorts the elements by cell; with `flags` (a device pointer, or null) retired elements go
  /// to no cell.
  void build(const vec<math::Vec3<T>>& x, const CellGrid<T>& g, const unsigned char* element_flags = nullptr) {
    grid = g;
    flags = element_flags;
    const Index n = static_cast<Index>(x.size());
    keys.resize(n);
    sorted.resize(n);
    Backend::for_each(
        n, detail::CellKeys<T>{thrust::raw_pointer_cast(x.data()), element_flags, g, static_cast<CellId>(g.cells()),
                               thrust::raw_pointer_cast(keys.data()), thrust::raw_pointer_cast(sorted.data())});
    // Stable, so that equal keys keep index order on every backend (determinism).
    thrust::stable_sort_by_key(Backend::policy(), keys.begin(), keys.end(), sorted.begin());
    const std::size_t nc = g.cells();
    begin.resize(nc);
    end.resize(nc);
    thrust::lower_bound(Backend::policy(), keys.begin(), keys.end(), thrust::counting_iterator<CellId>(0),
                        thrust::counting_iterator<CellId>(static_cast<CellId>(nc)), begin.begin());
    thrust::upper_bound(Backend::policy(), keys.begin(), keys.end(), thrust::counting_iterator<CellId>(0),
                        thrust::counting_iterator<CellId>(static_cast<CellId>(nc)), end.begin());
  }

  detail::PairScan<T> scanner(const vec<math::Vec3<T>>& x, const vec<T>& radius, T skin, BondRows bonds = {}) const {
    return {thrust::raw_pointer_cast(x.data()),
            thrust::raw_pointer_cast(radius.data()),
            thrust::raw_pointer_cast(sorted.data()),
            thrust::raw_pointer_cast(begin.data()),
            thrust::raw_pointer_cast(end.data()),
            grid,
            skin,
            bonds,
            flags};
  }
};

/// Half pair list (i < j) in CSR rows by i, plus the rows by j, so that each element gathers
/// the forces of its pairs in a fixed order without atomics.
template <class Backend>
struct PairRows {
  template <class U>
  using vec = typename Backend::template vector<U>;
  vec<Index> i, j;          ///< pair ends, i < j
  vec<PairIndex> offset;    ///< rows by i: pairs offset[i] .. offset[i+1]
  vec<PairIndex> by_j;      ///< pair indices sorted by j
  vec<PairIndex> offset_j;  ///< rows by j into by_j
  PairIndex size() const { return static_cast<PairIndex>(i.size()); }

  /// Builds the rows by j from i, j; n elements.
  void index_by_j(Index n) {
    vec<Index> keys(j);
    by_j.resize(keys.size());
    thrust::sequence(Backend::policy(), by_j.begin(), by_j.end());
    thrust::stable_sort_by_key(Backend::policy(), keys.begin(), keys.end(), by_j.begin());
    offset_j.resize(static_cast<std::size_t>(n) + 1);
    thrust::lower_bound(Backend::policy(), keys.begin(), keys.end(), thrust::counting_iterator<Index>(0),
                        thrust::counting_iterator<Index>(n + 1), offset_j.begin());
  }
};

/// Builds the contact candidate rows: pairs within ri + rj + skin, less those that `bonds` joins.
template <class Backend, class T>
void build_pairs(const CellIndex<Backend, T>& cells, const typename Backend::template vector<math::Vec3<T>>& x,
                 const typename Backend::template vector<T>& radius, T skin, PairRows<Backend>& rows,
                 BondRows bonds = {}) {
  const Index n = static_cast<Index>(x.size());
  const auto scan = cells.scanner(x, radius, skin, bonds);
  rows.offset.resize(static_cast<std::size_t>(n) + 1);
  Backend::for_each(n, detail::CountPairs<T>{scan, thrust::raw_pointer_cast(rows.offset.data())});
  rows.offset[n] = 0;
  thrust::exclusive_scan(Backend::policy(), rows.offset.begin(), rows.offset.end(), rows.offset.begin());
  const PairIndex total = rows.offset[n];
  rows.i.resize(total);
  rows.j.resize(total);
  Backend::for_each(
      n, detail::FillPairs<T>{scan, thrust::raw_pointer_cast(rows.offset.data()),
                              thrust::raw_pointer_cast(rows.i.data()), thrust::raw_pointer_cast(rows.j.data())});
  rows.index_by_j(n);
}

}  // namespace icedem::neighbor
