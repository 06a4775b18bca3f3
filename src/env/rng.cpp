#include "env/rng.hpp"

#include <cmath>
#include <numbers>

namespace ffr {

double standard_normal(Rng& rng) {
  const double u1 = 1.0 - uniform(rng, 0.0, 1.0);  // (0, 1]: log stays finite
  const double u2 = uniform(rng, 0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace ffr
