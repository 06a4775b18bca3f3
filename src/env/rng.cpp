#include "env/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ffr {

double standard_normal(Rng& rng) {
  const double u1 = 1.0 - uniform(rng, 0.0, 1.0);  // (0, 1]: log stays finite
  const double u2 = uniform(rng, 0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void shuffle(std::span<int> items, Rng& rng) {
  for (int i = static_cast<int>(items.size()) - 1; i > 0; --i) {
    const int j = uniform_index(rng, i + 1);
    std::swap(items[static_cast<std::size_t>(i)], items[static_cast<std::size_t>(j)]);
  }
}

}  // namespace ffr
