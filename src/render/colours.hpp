#pragma once
// The colours pictures are drawn with. They are 8-bit values so that a pixel drawn with
// one of them reads back exactly, and the GIF palette can contain each of them verbatim.
#include <array>
#include <cstdint>

#include "env/conflicts.hpp"

namespace ffr::colours {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

inline constexpr Rgb background{255, 255, 255};
inline constexpr Rgb text{35, 35, 35};
inline constexpr Rgb panel_frame{215, 215, 215};
inline constexpr Rgb target_slot{175, 175, 175};
inline constexpr Rgb target_link{205, 205, 205};
inline constexpr Rgb latch{30, 30, 30};
inline constexpr Rgb label{255, 255, 255};

/// A module's fill and outline for each state it can be drawn in.
struct ModuleStyle {
  Rgb fill;
  Rgb outline;
};
inline constexpr ModuleStyle moving{{70, 130, 180}, {35, 75, 115}};      // steel blue
inline constexpr ModuleStyle at_goal{{60, 165, 80}, {30, 100, 45}};      // green
inline constexpr ModuleStyle terminated{{155, 155, 155}, {95, 95, 95}};  // grey

inline constexpr Rgb collision{215, 25, 30};
inline constexpr Rgb disintegration{245, 140, 0};
inline constexpr Rgb closure{140, 45, 175};

inline constexpr Rgb conflict(ConflictKind kind) {
  switch (kind) {
    case ConflictKind::collision: return collision;
    case ConflictKind::disintegration: return disintegration;
    case ConflictKind::closure: return closure;
  }
  return collision;
}

/// Every colour above, for the GIF palette.
inline constexpr std::array drawn{background,          text,           panel_frame,
                                  target_slot,         target_link,    latch,
                                  label,               moving.fill,    moving.outline,
                                  at_goal.fill,        at_goal.outline, terminated.fill,
                                  terminated.outline,  collision,      disintegration,
                                  closure};

}  // namespace ffr::colours
