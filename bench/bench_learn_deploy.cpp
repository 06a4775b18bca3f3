// On-board inference: one module's deterministic action from the exported policy
// (src/deploy/policy_file.hpp, plain loops) against libtorch's forward pass of the same
// actor, for one module and for all 12 in one batch. The shipped appo-r2t policy:
// 77 inputs, two tanh layers of 64, 3 outputs. Also the greedy law alone: what a residual
// policy (learn.base = greedy) adds to each decision.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "deploy/policy_file.hpp"
#include "learn/networks.hpp"
#include "learn/policy.hpp"
#include "learn/policy_export.hpp"

namespace {

using namespace ffr;

const std::string kPolicy = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-r2t";

std::vector<float> random_observations(int count, int size) {
  std::mt19937 gen(1);
  std::normal_distribution<float> normal;
  std::vector<float> o(static_cast<std::size_t>(count) * size);
  for (float& x : o) x = normal(gen);
  return o;
}

void deployed_module_action(benchmark::State& state) {
  PolicyController torch_policy(kPolicy, true, 0);
  const std::vector<unsigned char> bytes = deploy::serialize(export_policy(torch_policy, 0));
  deploy::Policy policy;
  if (policy.load(bytes.data(), bytes.size()) != deploy::Status::ok) state.SkipWithError("export failed");
  const std::vector<float> obs = random_observations(1, policy.observation_size());
  float action[3];
  for (auto _ : state) {
    policy.act(obs.data(), action);
    benchmark::DoNotOptimize(action);
  }
}

void greedy_law_action(benchmark::State& state) {
  const std::vector<float> obs = random_observations(1, 77);
  float action[3];
  for (auto _ : state) {
    deploy::greedy_action(obs.data(), 8, deploy::GreedyParameters{}, action);
    benchmark::DoNotOptimize(action);
  }
}

/// Args: modules in the batch.
void torch_mean_action(benchmark::State& state) {
  PolicyController torch_policy(kPolicy, true, 0);
  const int modules = static_cast<int>(state.range(0));
  const int size = torch_policy.info().observation_size;
  std::vector<float> obs = random_observations(modules, size);
  torch::NoGradGuard no_grad;
  const torch::Tensor input = torch::from_blob(obs.data(), {modules, size});
  for (auto _ : state) {
    torch::Tensor mean = torch_policy.actor()->mean(input).clamp(-1, 1);
    benchmark::DoNotOptimize(mean.data_ptr<float>());
  }
  state.counters["time_per_module"] =
      benchmark::Counter(static_cast<double>(modules), benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(deployed_module_action);
BENCHMARK(greedy_law_action);
BENCHMARK(torch_mean_action)->Arg(1)->Arg(12);
BENCHMARK_MAIN();
