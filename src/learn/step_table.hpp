#pragma once
// A rollout's storage of one quantity: steps x agents x width values, contiguous in that
// order (the layout torch::from_blob and GAE read), viewed by step and by agent so that
// the layout is written here once instead of in index arithmetic at every use.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace ffr {

template <class T>
class StepTable {
 public:
  StepTable(int steps, int agents, int width = 1)
      : agents_(static_cast<std::size_t>(agents)),
        width_(static_cast<std::size_t>(width)),
        values_(static_cast<std::size_t>(steps) * agents_ * width_) {}

  /// Every agent's values at step t: agents x width.
  std::span<T> step(int t) { return std::span(values_).subspan(offset(t, 0), agents_ * width_); }
  std::span<const T> step(int t) const { return std::span(values_).subspan(offset(t, 0), agents_ * width_); }
  /// Agent k's width values at step t.
  std::span<T> row(int t, long k) { return std::span(values_).subspan(offset(t, k), width_); }
  /// Agent k's value at step t, in a table of width 1.
  T& at(int t, long k) { return values_[offset(t, k)]; }
  /// The value of flat row r = t * agents + k, in a table of width 1 (the sample index).
  T row_value(long r) const { return values_[static_cast<std::size_t>(r)]; }
  /// All values, in layout order.
  std::span<T> all() { return values_; }
  std::span<const T> all() const { return values_; }
  void fill(T value) { std::ranges::fill(values_, value); }
  int width() const { return static_cast<int>(width_); }

 private:
  std::size_t offset(int t, long k) const {
    return (static_cast<std::size_t>(t) * agents_ + static_cast<std::size_t>(k)) * width_;
  }

  std::size_t agents_, width_;
  std::vector<T> values_;
};

}  // namespace ffr
