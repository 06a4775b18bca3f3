#pragma once
#include <array>
#include <bit>
#include <cstdint>
#include <span>

#include "core/types.hpp"

namespace ffr {

/// The undirected link graph G of SPEC §1 (edge {i, j} iff i latched to j or j to i),
/// stored as one adjacency mask per module so that connectivity queries are a few
/// word operations and never allocate.
class LinkGraph {
 public:
  LinkGraph() = default;
  explicit LinkGraph(int modules) : size_(modules) {}
  /// The graph of a parent array.
  static LinkGraph from_parents(std::span<const int> parents);

  int size() const { return size_; }
  void link(int i, int j) { adjacency_[i] |= module_bit(j); adjacency_[j] |= module_bit(i); }
  void unlink(int i, int j) { adjacency_[i] &= ~module_bit(j); adjacency_[j] &= ~module_bit(i); }
  bool linked(int i, int j) const { return (adjacency_[i] >> j) & 1U; }
  ModuleMask neighbours(int i) const { return adjacency_[i]; }
  int edge_count() const;

  /// Modules reachable from `start` through edges whose both ends lie in `within`.
  ModuleMask reachable(int start, ModuleMask within = ~ModuleMask{0}) const;
  /// The connected component containing module i.
  ModuleMask component(int i) const { return reachable(i); }
  /// True when every module of `set` reaches every other through modules of `within`.
  bool connects(ModuleMask set, ModuleMask within = ~ModuleMask{0}) const;
  bool connected() const;
  /// True when i and j are already connected, i.e. a new edge {i, j} would close a cycle.
  bool would_close_cycle(int i, int j) const { return (reachable(i) >> j) & 1U; }

  bool operator==(const LinkGraph& other) const = default;

 private:
  int size_ = 0;
  std::array<ModuleMask, kMaxModules> adjacency_{};
};

/// Number of edges in both graphs over the number in either (1 when both are empty).
double jaccard(const LinkGraph& a, const LinkGraph& b);

}  // namespace ffr
