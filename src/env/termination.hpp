#pragma once
#include <span>
#include <string>

#include "env/graph.hpp"
#include "env/rng.hpp"
#include "env/settings.hpp"

namespace ffr {

/// The distributed termination protocol of SPEC §7. Messages travel along latched links
/// only, one hop per control step; each message is lost with probability `loss`.
///
/// Choices where the SPEC is silent (docs/formulas.md): a terminated module resends
/// Omega2 to its current children every step, so a lost message is retried; a module that
/// receives Omega2 terminates only if it is local_ok itself (a module that latched on
/// after the root's decision was not part of it); termination is final.
class DistributedTermination {
 public:
  void reset(int modules);

  /// One protocol round after control step t. `parents` is the topology, `local_ok` the
  /// modules at their target with their target parent. Updates terminated().
  void step(std::span<const int> parents, ModuleMask local_ok, double loss, Rng& rng);

  ModuleMask terminated() const { return terminated_; }
  /// Modules that sent Omega this round.
  ModuleMask omega() const { return omega_; }
  /// Modules acting as the protocol's virtual roots (lowest index on each cycle).
  ModuleMask virtual_roots() const { return virtual_roots_; }
  bool all_terminated() const { return modules_ > 0 && terminated_ == all_; }

 private:
  int modules_ = 0;
  ModuleMask all_ = 0;
  ModuleMask terminated_ = 0;
  ModuleMask omega_ = 0;
  ModuleMask virtual_roots_ = 0;
  std::array<ModuleMask, kMaxModules> omega_inbox_{};  ///< children whose Omega arrived
  ModuleMask omega2_inbox_ = 0;                         ///< modules an Omega2 reached
};

/// The lowest-index module on every directed cycle of the parent pointers.
ModuleMask cycle_virtual_roots(std::span<const int> parents);

}  // namespace ffr
