#pragma once
// Resizing the list-sized arrays. A plain resize past the capacity doubles it, and the lists
// grow by a few entries at a time as a pile settles: the first such build would hold twice the
// memory for good. Here the room taken is a sixteenth more than asked.
#include <cstddef>

namespace silodem {

template <class V>
void resizeWithHeadroom(V& v, size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
  v.resize(n);
}

// After v was filled by growing (which doubles), its room back to a sixteenth more than it
// holds: what is beyond an eighth goes back, and less than a sixteenth is made up.
template <class V>
void trimToHeadroom(V& v) {
  if (v.capacity() > v.size() + v.size() / 8) v.shrink_to_fit();
  if (v.capacity() < v.size() + v.size() / 16) v.reserve(v.size() + v.size() / 16);
}

}  // namespace silodem
