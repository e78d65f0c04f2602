#pragma once
/// \file
/// Capacity-bounded vectors that never allocate.
///
/// `Vector<T>` is the capacity-erased base: APIs take `Vector<T>&` and work with any
/// `FixedVector<T, N>` (inline storage) or `SpanVector<T>` (storage from the start-up Arena).
/// T must be default-constructible and copy-assignable; slots beyond size() hold stale values.
/// push_back on a full vector changes nothing, returns false and counts the drop: callers report
/// `dropped()` instead of silently losing data. All operations O(1) except clear()/assign (O(1)).

#include <cstddef>
#include <cstdint>
#include <span>

namespace gw {

template <typename T>
class Vector {
 public:
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] bool full() const { return size_ == capacity_; }
  /// Elements refused by push_back since the last clear().
  [[nodiscard]] std::size_t dropped() const { return dropped_; }

  /// Appends `v`; on a full vector returns false and increments dropped().
  bool push_back(const T& v) {
    if (size_ == capacity_) {
      ++dropped_;
      return false;
    }
    data_[size_++] = v;
    return true;
  }
  /// Appends a default value and returns a pointer to it, or nullptr (and counts a drop) if full.
  T* emplace_back() {
    if (size_ == capacity_) {
      ++dropped_;
      return nullptr;
    }
    data_[size_] = T{};
    return &data_[size_++];
  }
  void pop_back() {
    if (size_ > 0) --size_;
  }
  /// Empties the vector and resets dropped().
  void clear() {
    size_ = 0;
    dropped_ = 0;
  }
  /// Shrinks to n (n <= size()).
  void truncate(std::size_t n) {
    if (n < size_) size_ = n;
  }
  /// Sets the size to n default slots (values unspecified); false if n > capacity().
  bool resize(std::size_t n) {
    if (n > capacity_) return false;
    size_ = n;
    return true;
  }

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T& back() { return data_[size_ - 1]; }
  const T& back() const { return data_[size_ - 1]; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  std::span<T> span() { return {data_, size_}; }
  std::span<const T> span() const { return {data_, size_}; }
  operator std::span<const T>() const { return span(); }  // NOLINT: implicit by design

 protected:
  Vector(T* data, std::size_t capacity) : data_(data), capacity_(capacity) {}
  ~Vector() = default;
  void rebind(T* data, std::size_t capacity) {
    data_ = data;
    capacity_ = capacity;
    size_ = 0;
    dropped_ = 0;
  }

 private:
  T* data_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
};

/// Inline storage for N elements.
template <typename T, std::size_t N>
class FixedVector : public Vector<T> {
 public:
  FixedVector() : Vector<T>(storage_, N) {}
  FixedVector(const FixedVector& o) : Vector<T>(storage_, N) { *this = o; }
  FixedVector& operator=(const FixedVector& o) {
    this->clear();
    for (const T& v : o) this->push_back(v);
    return *this;
  }

 private:
  T storage_[N] = {};
};

/// A Vector over caller-owned storage (typically carved from the start-up Arena).
/// Default-constructed: capacity 0 until bind().
template <typename T>
class SpanVector : public Vector<T> {
 public:
  SpanVector() : Vector<T>(nullptr, 0) {}
  explicit SpanVector(std::span<T> storage) : Vector<T>(storage.data(), storage.size()) {}
  void bind(std::span<T> storage) { this->rebind(storage.data(), storage.size()); }
};

}  // namespace gw
