#pragma once
// Per-thread scratch, each thread's region on whole pages of its own.
// Why pages: a thread's hot scratch that shares a cache line, or merely a page, with memory
// another core writes costs that core a miss at each touch, and the processors' prefetchers
// (which run along a page, not past it) pull whole neighbourhoods of a stream. On the 2-core
// machine of the README the pair stage's own sums, in one plain vector for both threads, sat
// in the heap next to what the other thread touched at every step: the second thread's pair
// forces took a fifth longer than the same blocks on one thread (README, "Measured on
// 2026-12-22, session 17").
// Regions start on a page and take whole pages, so nothing else can share their lines or be
// pulled in with them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>

namespace silodem {

template <class T>
class ThreadPages {
  static_assert(std::is_trivially_copyable<T>::value, "regions are cleared and dropped as raw memory");

 public:
  static constexpr size_t kPage = 4096;

  ThreadPages() = default;
  ThreadPages(const ThreadPages&) = delete;
  ThreadPages& operator=(const ThreadPages&) = delete;
  ThreadPages(ThreadPages&& o) noexcept { swap(o); }
  ThreadPages& operator=(ThreadPages&& o) noexcept {
    swap(o);
    return *this;
  }
  ~ThreadPages() { release(); }

  // At least `threads` regions of at least `perThread` elements. Growing clears every region
  // to T{} and never shrinks either count (a team that changes size does not reallocate back
  // and forth); a call that needs no more room changes nothing (the contents stay).
  void reserve(int threads, size_t perThread) {
    const size_t stride = (std::max<size_t>(perThread, 1) * sizeof(T) + kPage - 1) / kPage * kPage;
    if (threads <= threads_ && stride <= strideBytes_) return;
    const int keepThreads = std::max({threads, threads_, 1});
    const size_t keepStride = std::max(stride, strideBytes_);
    release();
    threads_ = keepThreads;
    strideBytes_ = keepStride;
    data_ = static_cast<unsigned char*>(::operator new(bytes(), std::align_val_t{kPage}));
    for (int t = 0; t < threads_; ++t)
      for (size_t k = 0; k < elements(); ++k) ::new (region(t) + k) T{};
  }
  T* region(int t) const { return reinterpret_cast<T*>(data_ + static_cast<size_t>(t) * strideBytes_); }
  int threads() const { return threads_; }
  size_t elements() const { return strideBytes_ / sizeof(T); }  // per region
  size_t bytes() const { return static_cast<size_t>(threads_) * strideBytes_; }

 private:
  void release() {
    if (data_) ::operator delete(data_, std::align_val_t{kPage});
    data_ = nullptr;
    threads_ = 0;
    strideBytes_ = 0;
  }
  void swap(ThreadPages& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(threads_, o.threads_);
    std::swap(strideBytes_, o.strideBytes_);
  }

  unsigned char* data_ = nullptr;
  int threads_ = 0;
  size_t strideBytes_ = 0;
};

}  // namespace silodem
