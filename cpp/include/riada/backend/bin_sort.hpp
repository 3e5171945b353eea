// The last step of the counting sort (backend/host_primitives.hpp, backend/cuda/cuda.hpp):
// one bin's particles [first, last) ordered by `tie` (the particle id), so that the sort
// depends only on keys and ids. Insertion sort: a bin holds tens of particles.
#pragma once

#include "riada/config.hpp"

namespace riada::backend {

RIADA_HD void sort_bin_by_tie(Index* first, Index* last, const Index* tie) {
  for (Index* p = first + 1; p < last; ++p) {
    const Index v = *p;
    const Index tv = tie[v];
    Index* q = p;
    while (q > first && tie[*(q - 1)] > tv) {
      *q = *(q - 1);
      --q;
    }
    *q = v;
  }
}

}  // namespace riada::backend
