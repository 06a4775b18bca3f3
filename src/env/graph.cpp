#include "env/graph.hpp"

namespace ffr {

LinkGraph LinkGraph::from_parents(std::span<const int> parents) {
  LinkGraph g(static_cast<int>(parents.size()));
  for (int i = 0; i < g.size(); ++i) {
    if (parents[i] >= 0) g.link(i, parents[i]);
  }
  return g;
}

int LinkGraph::edge_count() const {
  int twice = 0;
  for (int i = 0; i < size_; ++i) twice += mask_count(adjacency_[i]);
  return twice / 2;
}

ModuleMask LinkGraph::reachable(int start, ModuleMask within) const {
  ModuleMask seen = module_bit(start);
  ModuleMask frontier = seen;
  while (frontier != 0) {
    ModuleMask next = 0;
    for (ModuleMask f = frontier; f != 0; f &= f - 1) next |= adjacency_[std::countr_zero(f)];
    next &= within & ~seen;
    seen |= next;
    frontier = next;
  }
  return seen;
}

bool LinkGraph::connects(ModuleMask set, ModuleMask within) const {
  if (set == 0) return true;
  const ModuleMask reached = reachable(std::countr_zero(set), within | set);
  return (set & ~reached) == 0;
}

bool LinkGraph::connected() const {
  if (size_ == 0) return true;
  return connects(first_modules(size_), first_modules(size_));
}

double jaccard(const LinkGraph& a, const LinkGraph& b) {
  int both = 0, either = 0;
  for (int i = 0; i < a.size(); ++i) {
    // Each undirected edge counted once, from its lower end.
    const ModuleMask higher = i == 63 ? 0 : ~(module_bit(i + 1) - 1);
    both += mask_count(a.neighbours(i) & b.neighbours(i) & higher);
    either += mask_count((a.neighbours(i) | b.neighbours(i)) & higher);
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / either;
}

}  // namespace ffr
