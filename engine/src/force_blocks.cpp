#include "force_blocks.h"
#include "headroom.h"

#include <algorithm>

namespace silodem {

void ForceBlocks::build(const NeighborList& list, int n, bool torques) {
  for (int b = 0; b <= kBlocks; ++b) blockStart[b] = static_cast<int32_t>(static_cast<int64_t>(n) * b / kBlocks);
  crossBegin.resize(n);
  crossSlot.assign(n + 1, 0);
  int b = 0;
  for (int i = 0; i < n; ++i) {
    while (i >= blockStart[b + 1]) ++b;
    const auto first = list.partner.begin() + list.offsets[i], last = list.partner.begin() + list.offsets[i + 1];
    crossBegin[i] = static_cast<int32_t>(std::lower_bound(first, last, blockStart[b + 1]) - list.partner.begin());
    crossSlot[i + 1] = crossSlot[i] + (list.offsets[i + 1] - crossBegin[i]);
  }
  const int slots = crossSlot[n];
  revOffsets.assign(n + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int e = crossBegin[i]; e < list.offsets[i + 1]; ++e) ++revOffsets[list.partner[e] + 1];
  for (int i = 0; i < n; ++i) revOffsets[i + 1] += revOffsets[i];
  resizeWithHeadroom(revSlots, slots);
  std::vector<int32_t> fill(revOffsets.begin(), revOffsets.end() - 1);
  for (int i = 0; i < n; ++i)
    for (int e = crossBegin[i]; e < list.offsets[i + 1]; ++e)
      revSlots[fill[list.partner[e]]++] = crossSlot[i] + (e - crossBegin[i]);
  resizeWithHeadroom(crossF, slots);
  resizeWithHeadroom(crossT, torques ? slots : 0);
}

size_t ForceBlocks::bytes() const {
  return (crossBegin.capacity() + crossSlot.capacity() + revOffsets.capacity() + revSlots.capacity()) * 4 +
         (crossF.capacity() + crossT.capacity()) * sizeof(Vec3);
}

}  // namespace silodem
