#include "plan/segment_disk.hpp"

#include <algorithm>
#include <cmath>

namespace ffr {

double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a;
  const double length2 = d.squaredNorm();
  const double s = length2 > 0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + s * d - p).norm();
}

bool segment_clears_disk(const Vec2& a, const Vec2& b, const Vec2& centre, double clearance) {
  return segment_point_distance(a, b, centre) >= clearance;
}

double segment_clear_fraction(const Vec2& a, const Vec2& b, const Vec2& centre, double clearance) {
  if ((a - centre).norm() < clearance) return 0.0;
  if (segment_clears_disk(a, b, centre, clearance)) return 1.0;
  // First root of |a + s d - c|^2 = clearance^2; a lies outside, so the smaller root is in [0, 1].
  const Vec2 d = b - a;
  const Vec2 f = a - centre;
  const double qa = d.squaredNorm();
  const double qb = 2 * f.dot(d);
  const double qc = f.squaredNorm() - clearance * clearance;
  const double root = std::sqrt(std::max(0.0, qb * qb - 4 * qa * qc));
  return std::clamp((-qb - root) / (2 * qa), 0.0, 1.0);
}

}  // namespace ffr
