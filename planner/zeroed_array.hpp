#pragma once
// A fixed-size array of trivially copyable records whose bytes start as zero, in fresh anonymous pages
// of its own: only the pages a search touches are ever faulted in, instead of every page being written
// once by a fill, and an array of 2 MB or more asks for transparent huge pages, so that touching it
// costs one fault per 2 MB instead of one per 4 KB (docs/planner.md, "Whole process").
#include <sys/mman.h>

#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>
#include <vector>

namespace mloco::planner {

constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;

/// Allocator of the planner's per-map tables: a block of 2 MB or more gets anonymous pages of its own
/// with transparent huge pages asked for (one page fault per 2 MB when it is first written), smaller
/// ones come from operator new.
template <class T>
struct LargePageAllocator {
  using value_type = T;
  LargePageAllocator() = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageBytes) return static_cast<T*>(::operator new(bytes));
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: no error if refused
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageBytes)
      ::operator delete(static_cast<void*>(p));
    else
      munmap(static_cast<void*>(p), bytes);
  }
  template <class U>
  bool operator==(const LargePageAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const LargePageAllocator<U>&) const {
    return false;
  }
};

/// A per-map table (see LargePageAllocator).
template <class T>
using MapTable = std::vector<T, LargePageAllocator<T>>;

template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable_v<T>, "records are used as plain bytes");

 public:
  ZeroedArray() = default;
  ZeroedArray(const ZeroedArray&) = delete;
  ZeroedArray& operator=(const ZeroedArray&) = delete;
  ~ZeroedArray() { release(); }

  /// `n` records, every byte zero; the previous contents are gone.
  void assignZero(std::size_t n) {
    release();
    if (n == 0) return;
    bytes_ = n * sizeof(T);
    void* p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    if (bytes_ >= kHugePageBytes) madvise(p, bytes_, MADV_HUGEPAGE);  // advice only: no error if refused
    data_ = static_cast<T*>(p);
    size_ = n;
  }
  /// Sets every byte to zero again, keeping the size.
  void clear() {
    if (size_) std::memset(static_cast<void*>(data_), 0, size_ * sizeof(T));
  }

  std::size_t size() const { return size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  void release() {
    if (data_) munmap(static_cast<void*>(data_), bytes_);
    data_ = nullptr;
    size_ = 0;
    bytes_ = 0;
  }
  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t bytes_ = 0;
};

}  // namespace mloco::planner
