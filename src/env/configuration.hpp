#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace ffr {

/// Parent index of a module whose connector is free.
inline constexpr int kNoParent = -1;

/// A configuration x = (P, parent) of SPEC §2: module centres and, for each module, the
/// module its connector is latched to (kNoParent when free).
struct Configuration {
  std::string name;
  double radius = 0.5;
  std::vector<Vec2> positions;
  std::vector<int> parents;

  int size() const { return static_cast<int>(positions.size()); }
  Vec2 centroid() const;
  void translate(const Vec2& offset);
};

/// The first rule of SPEC §2 that a configuration breaks, and the modules involved.
struct ValidationIssue {
  std::string rule;  ///< "size", "parent-range", "self-parent", "mutual-parent", "overlap", "latch-gap",
                     ///< "disconnected"
  std::vector<int> modules;
  std::string message;
};

/// Tolerances of the validity rules (SPEC §1-2).
struct ValidityTolerances {
  double overlap = 0.01;   ///< centres closer than 2r - overlap overlap
  double touching = 0.05;  ///< latched centres farther than 2r + touching do not touch (c_tol)
};

/// Checks a configuration against SPEC §2; nullopt when valid.
std::optional<ValidationIssue> validate(const Configuration& config,
                                        const ValidityTolerances& tol = {});

}  // namespace ffr
