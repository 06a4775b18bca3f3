#pragma once
#include "env/configuration.hpp"

namespace ffr {

/// Distance from point `p` to the closed segment [a, b] (closed form: the projection of p
/// clamped to the segment). A degenerate segment is its point.
double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p);

/// True when the centre of a module moving along [a, b] stays at least `clearance` from
/// `centre` everywhere on the segment: the exact continuous test for one disk obstacle.
bool segment_clears_disk(const Vec2& a, const Vec2& b, const Vec2& centre, double clearance);

/// The largest fraction s in [0, 1] such that [a, a + s (b - a)] clears the disk; 1 when the
/// whole segment does, 0 when a itself does not.
double segment_clear_fraction(const Vec2& a, const Vec2& b, const Vec2& centre, double clearance);

}  // namespace ffr
