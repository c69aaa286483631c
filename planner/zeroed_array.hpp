#pragma once
// A fixed-size array of trivially copyable records whose bytes start as zero, allocated with calloc:
// a large one comes straight from fresh (zero) pages, so that only the pages a search touches are ever
// faulted in, instead of every page being written once by a fill (docs/planner.md, "Whole process").
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>

namespace mloco::planner {

template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable_v<T>, "records are used as plain bytes");

 public:
  ZeroedArray() = default;
  ZeroedArray(const ZeroedArray&) = delete;
  ZeroedArray& operator=(const ZeroedArray&) = delete;
  ~ZeroedArray() { std::free(data_); }

  /// `n` records, every byte zero; the previous contents are gone.
  void assignZero(std::size_t n) {
    std::free(data_);
    data_ = nullptr;
    size_ = 0;
    if (n == 0) return;
    data_ = static_cast<T*>(std::calloc(n, sizeof(T)));
    if (!data_) throw std::bad_alloc();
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
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace mloco::planner
