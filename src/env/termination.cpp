#include "env/termination.hpp"

#include "core/error.hpp"

namespace ffr {

ModuleMask cycle_virtual_roots(std::span<const int> parents) {
  const int n = static_cast<int>(parents.size());
  std::array<int, kMaxModules> walk{};
  walk.fill(-1);
  ModuleMask roots = 0;
  for (int start = 0; start < n; ++start) {
    int v = start;
    while (v >= 0 && walk[v] < 0) {
      walk[v] = start;
      v = parents[v];
    }
    if (v < 0 || walk[v] != start) continue;  // reached a root, or an earlier walk
    int lowest = v;
    for (int u = parents[v]; u != v; u = parents[u]) lowest = std::min(lowest, u);
    roots |= module_bit(lowest);
  }
  return roots;
}

void DistributedTermination::reset(int modules) {
  modules_ = modules;
  all_ = first_modules(modules);
  terminated_ = omega_ = virtual_roots_ = omega2_inbox_ = 0;
  omega_inbox_.fill(0);
}

void DistributedTermination::step(std::span<const int> parents, ModuleMask local_ok, double loss,
                                  Rng& rng) {
  const auto delivered = [&] { return loss <= 0 || uniform(rng, 0.0, 1.0) >= loss; };
  virtual_roots_ = cycle_virtual_roots(parents);
  std::array<int, kMaxModules> parent{};
  std::array<ModuleMask, kMaxModules> children{};
  for (int i = 0; i < modules_; ++i) {
    parent[i] = (virtual_roots_ & module_bit(i)) ? -1 : parents[i];
    if (parent[i] >= 0) children[parent[i]] |= module_bit(i);
  }

  // Omega2 that arrived this round stops the receivers that are in place themselves.
  terminated_ |= omega2_inbox_ & local_ok;

  omega_ = 0;
  for (int i = 0; i < modules_; ++i) {
    const bool subtree_ok = (children[i] & ~omega_inbox_[i]) == 0;
    if ((local_ok & module_bit(i)) && subtree_ok) omega_ |= module_bit(i);
  }
  for (int i = 0; i < modules_; ++i) {
    if (parent[i] < 0 && (omega_ & module_bit(i))) terminated_ |= module_bit(i);
  }

  // Messages sent this round arrive in the next one: one hop per control step.
  omega_inbox_.fill(0);
  omega2_inbox_ = 0;
  for (int i = 0; i < modules_; ++i) {
    if (parent[i] >= 0 && (omega_ & module_bit(i)) && delivered()) omega_inbox_[parent[i]] |= module_bit(i);
    if (!(terminated_ & module_bit(i))) continue;
    for (ModuleMask c = children[i]; c != 0; c &= c - 1) {
      if (delivered()) omega2_inbox_ |= module_bit(std::countr_zero(c));
    }
  }
}

}  // namespace ffr
