// Training cost: end-to-end agent-steps/s of whole iterations (collection, GAE, PPO epochs,
// meta step), and the PPO update's cost per 1,000 samples, at 1 and 2 libtorch threads and
// 1 and 2 OpenBLAS threads; and one minibatch's hidden activation: the first layer's
// product, libtorch's tanh and vector_tanh on its 2,048 x 64 output.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "learn/trainer.hpp"
#include "learn/vector_tanh.hpp"

namespace {

using namespace ffr;

RunSettings r2t12(Algorithm algo, int torch_threads, MetaEstimator meta_estimator = MetaEstimator::automatic) {
  RunSettings s;
  s.env.task.modules = 12;
  s.learn.algo = algo;
  s.learn.torch_threads = torch_threads;
  s.learn.meta_estimator = meta_estimator;
  return s;
}

std::string scratch() {
  const auto dir = std::filesystem::temp_directory_path() / ("ffr_bench_learn_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Args: libtorch threads, OpenBLAS threads. One iteration = 16 worlds x 12 modules until
/// their episodes end.
void train_iteration(benchmark::State& state, Algorithm algo, MetaEstimator meta_estimator) {
  Trainer trainer(r2t12(algo, static_cast<int>(state.range(0)), meta_estimator), 1, scratch());
  configure_threads(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::int64_t samples = 0;
  for (auto _ : state) {
    const std::int64_t before = trainer.agent_steps();
    trainer.iterate();
    samples += trainer.agent_steps() - before;
  }
  state.counters["agent_steps/s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
  state.counters["samples/iteration"] = static_cast<double>(samples) / static_cast<double>(state.iterations());
}

/// The PPO update alone on a synthetic batch, reported per 1,000 samples.
void update(benchmark::State& state) {
  const RunSettings s = r2t12(Algorithm::appo, static_cast<int>(state.range(0)));
  configure_threads(s.learn.torch_threads, static_cast<int>(state.range(1)));
  retain_freed_memory();
  auto method = make_method(s.learn, 12);
  const int obs = 77;
  PpoLearner learner(s.learn, *method, obs, obs);
  const long n = 16384;
  torch::manual_seed(0);
  SampleBatch b;
  b.observations = torch::randn({n, obs});
  b.raw_actions = torch::randn({n, 3});
  b.log_probs = torch::full({n}, -3.0f);
  b.modules = torch::arange(n, torch::kLong).remainder(12);
  b.noise = torch::zeros({n});
  b.critic_input = b.observations;
  for (int k = 0; k < 3; ++k) {
    b.returns.push_back(torch::randn({n}));
    b.old_values.push_back(torch::zeros({n}));
    b.advantages.push_back(torch::randn({n}));
  }
  Rng rng(1);
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) learner.update(b, rng);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["ms_per_1k_samples"] = 1e3 * seconds / (static_cast<double>(state.iterations()) * n / 1000.0);
}

/// A 2,048-row minibatch through a 77 -> 64 layer, then tanh; one thread of each library.
struct Activation {
  Activation() {
    configure_threads(1, 1);
    torch::manual_seed(0);
  }
  torch::Tensor input = torch::randn({2048, 77}), weight = torch::randn({64, 77}), bias = torch::randn({64});
  torch::Tensor hidden = torch::addmm(bias, input, weight.t());
};

void activation_product(benchmark::State& state) {
  Activation a;
  for (auto _ : state) benchmark::DoNotOptimize(torch::addmm(a.bias, a.input, a.weight.t()));
}

void activation_libtorch_tanh(benchmark::State& state) {
  Activation a;
  for (auto _ : state) benchmark::DoNotOptimize(torch::tanh(a.hidden));
}

void activation_vector_tanh(benchmark::State& state) {
  Activation a;
  torch::Tensor out = torch::empty_like(a.hidden);
  const auto n = static_cast<std::size_t>(a.hidden.numel());
  for (auto _ : state) {
    vector_tanh(std::span<const float>(a.hidden.data_ptr<float>(), n), std::span<float>(out.data_ptr<float>(), n));
    benchmark::DoNotOptimize(out.data_ptr<float>());
  }
}

}  // namespace

BENCHMARK(activation_product)->Unit(benchmark::kMicrosecond);
BENCHMARK(activation_libtorch_tanh)->Unit(benchmark::kMicrosecond);
BENCHMARK(activation_vector_tanh)->Unit(benchmark::kMicrosecond);

// {libtorch threads, OpenBLAS threads}
// APPO's default meta estimator is the per-sample one; appo_factorised is CoPO's form.
BENCHMARK_CAPTURE(train_iteration, appo, Algorithm::appo, MetaEstimator::automatic)
    ->Args({1, 1})->Args({2, 1})->Args({1, 2})->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();
BENCHMARK_CAPTURE(train_iteration, appo_factorised, Algorithm::appo, MetaEstimator::copo)
    ->Args({1, 1})->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();
BENCHMARK_CAPTURE(train_iteration, ippo1, Algorithm::ippo1, MetaEstimator::automatic)
    ->Args({1, 1})->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();
BENCHMARK(update)->Args({1, 1})->Args({2, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

BENCHMARK_MAIN();
