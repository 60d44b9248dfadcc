// SPDX-License-Identifier: MIT
// Contact history carried from one neighbour list to the next by key.
#pragma once

#include "icedem/core/macros.hpp"
#include "icedem/core/types.hpp"

namespace icedem::neighbor {

/// Carries contact history from the old rows to the new ones by key (element, partner); a
/// partner that is new starts from rest.
template <class History>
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
      History h{};
      for (PairIndex o = ob; o < oe; ++o)
        if (old_partner[o] == new_partner[q]) {
          h = old_history[o];
          break;
        }
      new_history[q] = h;
    }
  }
};
}  // namespace icedem::neighbor
