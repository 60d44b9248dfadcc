// SPDX-License-Identifier: MIT
// Contact history carried from one neighbour list to the next by key.
#pragma once

#include "icedem/core/macros.hpp"
#include "icedem/core/types.hpp"

namespace icedem::neighbor {

/// The history of one contact point of a pair whose shapes touch in several points, with the
/// feature key the shape emitted it under plus one (0: the slot is free). A point keeps its
/// history while the shape emits it under the same key (a corner of one body on the other's
/// face stays that corner as it slides).
template <class History>
struct KeyedHistory {
  History history{};
  unsigned key = 0;
  /// True if the history's numbers are finite, where its type can say (History::finite()).
  ICEDEM_HD bool finite() const {
    if constexpr (requires { history.finite(); })
      return history.finite();
    else
      return true;
  }
};

/// Carries contact history from the old rows to the new ones by key (element, partner); a
/// partner that is new starts from rest. A row holds K consecutive slots (K contact points of
/// one pair, KeyedHistory), carried together.
template <class History, int K = 1>
struct CarryHistory {
  const PairIndex* new_offset;
  const unsigned* new_partner;
  History* new_history;
  const PairIndex* old_offset;
  const unsigned* old_partner;
  const History* old_history;
  ICEDEM_HD void operator()(Index i) const {
    const PairIndex ob = old_offset[i], oe = old_offset[i + 1];
    for (PairIndex q = new_offset[i]; q < new_offset[i + 1]; ++q) {
      PairIndex from = oe;
      for (PairIndex o = ob; o < oe; ++o)
        if (old_partner[o] == new_partner[q]) {
          from = o;
          break;
        }
      for (int k = 0; k < K; ++k) new_history[q * K + k] = from < oe ? old_history[from * K + k] : History{};
    }
  }
};
}  // namespace icedem::neighbor
