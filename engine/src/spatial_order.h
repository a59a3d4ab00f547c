#pragma once
// The order particles are stored in: mobile grains cell by cell (z, then y, then x), then the
// immobile base grains, also cell by cell. Neighbours in space are then neighbours in memory,
// and the integration loops run over the mobile range without a test per grain.
#include <cstdint>
#include <vector>

#include "silodem/engine/particles.h"

namespace silodem {

// perm[k] = the current index of the particle that goes to slot k. Stable: within a cell the
// current order is kept, so the result depends only on the positions and the current order.
std::vector<int32_t> spatialOrder(const CacheLineVector<Vec3>& pos, const CacheLineVector<uint8_t>& immobile,
                                  double cellSize);

// out[k] = in[perm[k]]: into the order perm describes. out is left empty if the sizes differ.
template <class In, class Out>
void gatherBy(const In& in, const std::vector<int32_t>& perm, Out& out) {
  out.resize(in.size() == perm.size() ? perm.size() : 0);
  for (size_t k = 0; k < out.size(); ++k) out[k] = in[perm[k]];
}

// out[perm[k]] = in[k]: back from that order. out is left empty if the sizes differ.
template <class In, class Out>
void scatterBy(const In& in, const std::vector<int32_t>& perm, Out& out) {
  out.resize(in.size() == perm.size() ? perm.size() : 0);
  for (size_t k = 0; k < out.size(); ++k) out[perm[k]] = in[k];
}

// Applies perm to an array in place (v'[k] = v[perm[k]]); arrays of another length are left alone.
template <class V>
void permute(V& v, const std::vector<int32_t>& perm, V& scratch) {
  if (v.size() != perm.size()) return;
  gatherBy(v, perm, scratch);
  v.swap(scratch);
}

}  // namespace silodem
