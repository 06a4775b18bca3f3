#pragma once
#include <span>

namespace ffr {

/// Generalised advantage estimation over a rollout of T steps for A agents, row-major
/// [t][agent]. `values` has T + 1 rows (the last is the bootstrap value of the state after
/// the rollout); `dones[t][agent]` = 1 when the agent's episode ended with step t, so
/// nothing is bootstrapped across it. Writes advantages and returns (A + V), T rows each:
///   delta_t = r_t + gamma V_{t+1} (1 - done_t) - V_t
///   A_t = delta_t + gamma lambda (1 - done_t) A_{t+1}
void compute_gae(std::span<const float> rewards, std::span<const float> values, std::span<const float> dones,
                 int steps, int agents, double gamma, double lambda, std::span<float> advantages,
                 std::span<float> returns);

}  // namespace ffr
