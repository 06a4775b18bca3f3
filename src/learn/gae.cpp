#include "learn/gae.hpp"

#include <cstddef>

namespace ffr {

void compute_gae(std::span<const float> rewards, std::span<const float> values, std::span<const float> dones,
                 int steps, int agents, double gamma, double lambda, std::span<float> advantages,
                 std::span<float> returns) {
  for (int a = 0; a < agents; ++a) {
    double next_advantage = 0;
    for (int t = steps - 1; t >= 0; --t) {
      const std::size_t k = static_cast<std::size_t>(t) * agents + a;
      const double live = 1.0 - dones[k];
      const double delta = rewards[k] + gamma * values[k + agents] * live - values[k];
      next_advantage = delta + gamma * lambda * live * next_advantage;
      advantages[k] = static_cast<float>(next_advantage);
      returns[k] = static_cast<float>(next_advantage + values[k]);
    }
  }
}

}  // namespace ffr
