#pragma once
// Vectors whose storage is laid out on cache lines: by default element 0 begins a line; inside a
// LineStart scope, the allocations made begin a line at a chosen byte offset instead. Each
// thread of a step owns a contiguous range of every per-grain array, and the engine puts the
// start of the second thread's range on a line (Simulation: placeThreadBoundaryOnLines), so
// that with two threads no line of those arrays holds grains of both and neither core waits
// for the other's copy of a line only it uses (false sharing). The ranges themselves (the
// force blocks) stay where they are: moving them would change the order of the force sums.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <vector>

namespace silodem {

inline constexpr std::size_t kCacheLine = 64;

// The byte offset, within the allocations made on this thread, that begins a cache line.
inline thread_local std::size_t tlLineStartBytes = 0;

// Allocations made in its lifetime on this thread begin a line `bytes` into their storage.
class LineStart {
 public:
  explicit LineStart(std::size_t bytes) : previous_(tlLineStartBytes) { tlLineStartBytes = bytes % kCacheLine; }
  ~LineStart() { tlLineStartBytes = previous_; }
  LineStart(const LineStart&) = delete;
  LineStart& operator=(const LineStart&) = delete;

 private:
  std::size_t previous_;
};

template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() noexcept = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}

  // A line-aligned block with a line of room in front: the storage starts where the chosen
  // offset falls on a line, and the block's own address is kept just before it.
  T* allocate(std::size_t n) {
    char* block = static_cast<char*>(::operator new(n * sizeof(T) + 2 * kCacheLine, std::align_val_t{kCacheLine}));
    char* data = block + kCacheLine + (kCacheLine - tlLineStartBytes) % kCacheLine;
    std::memcpy(data - sizeof(char*), &block, sizeof(char*));
    return reinterpret_cast<T*>(data);
  }
  void deallocate(T* p, std::size_t) noexcept {
    char* block;
    std::memcpy(&block, reinterpret_cast<char*>(p) - sizeof(char*), sizeof(char*));
    ::operator delete(block, std::align_val_t{kCacheLine});
  }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const CacheLineAllocator<U>&) const noexcept { return false; }
};

template <class T>
using CacheLineVector = std::vector<T, CacheLineAllocator<T>>;

// Whether element k of v begins a cache line.
template <class T>
bool beginsLine(const CacheLineVector<T>& v, std::size_t k) {
  return reinterpret_cast<std::uintptr_t>(v.data() + k) % kCacheLine == 0;
}

// Moves v's storage, if need be, so that element k begins a cache line (same contents, same
// capacity).
template <class T>
void putOnLine(CacheLineVector<T>& v, std::size_t k) {
  if (v.empty() || k >= v.size() || beginsLine(v, k)) return;
  const LineStart at(k * sizeof(T));
  CacheLineVector<T> moved;
  moved.reserve(v.capacity());
  moved.assign(v.begin(), v.end());
  v.swap(moved);
}

}  // namespace silodem
