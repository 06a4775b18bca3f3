#pragma once
// The basic types every layer shares: a point of the plane and a set of modules.
#include <Eigen/Core>
#include <bit>
#include <cstdint>

namespace ffr {

using Vec2 = Eigen::Vector2d;

/// Largest number of modules a configuration may have: module sets are 64-bit masks.
inline constexpr int kMaxModules = 64;

/// A set of modules as a bit mask (bit i = module i); N <= kMaxModules.
using ModuleMask = std::uint64_t;

inline constexpr ModuleMask module_bit(int i) { return ModuleMask{1} << i; }
inline int mask_count(ModuleMask m) { return std::popcount(m); }
/// The set of modules 0 .. n-1.
inline constexpr ModuleMask first_modules(int n) { return n == kMaxModules ? ~ModuleMask{0} : module_bit(n) - 1; }

}  // namespace ffr
