#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "env/configuration.hpp"

namespace ffr {

/// Where a module's centre can go among standing modules, on a square grid over a box:
/// a cell is blocked when its centre is closer than `clearance` to a standing module.
/// Used for the cheap reachability questions of the ordering (can this module get out, is
/// this slot still reachable); the exact answer for a committed move comes from OMPL.
class FreeSpaceGrid {
 public:
  FreeSpaceGrid(const Vec2& lower, const Vec2& upper, double cell);

  /// Blocks the cells around `centres`; the previous obstacles are forgotten.
  void set_obstacles(std::span<const Vec2> centres, double clearance);
  /// Marks the free cells 4-connected to the cell of `seed` (none when it is blocked).
  void flood_from(const Vec2& seed);
  /// Marks the free cells connected to the border of the box.
  void flood_from_border();
  /// True when the last flood reached `point` (its cell or, for a point on the edge of the
  /// free space, a neighbouring cell).
  bool reached(const Vec2& point) const;

 private:
  int index(int x, int y) const { return y * width_ + x; }
  void flood(std::vector<int>& frontier);

  Vec2 lower_;
  double cell_;
  int width_, height_;
  std::vector<std::uint8_t> blocked_, reached_;
};

}  // namespace ffr
