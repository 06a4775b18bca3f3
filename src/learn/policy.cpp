#include "learn/policy.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <utility>

#include "core/error.hpp"
#include "env/env.hpp"
#include "learn/networks.hpp"
#include "learn/trainer.hpp"

namespace ffr {

std::string checkpoint_path(const std::string& path) {
  return std::filesystem::is_directory(path) ? path + "/checkpoint.pt" : path;
}

PolicyController::PolicyController(const std::string& path, bool deterministic, int observation_size)
    : deterministic_(deterministic) {
  const std::string file = checkpoint_path(path);
  torch::serialize::InputArchive archive;
  info_ = read_checkpoint(file, archive);
  settings_ = run_settings_from_json(info_.settings);
  action_map_ = ActionMap(settings_.learn.base, base_tuning(settings_.learn), settings_.env);
  if (observation_size > 0 && observation_size != info_.observation_size) {
    throw Error("policy '" + file + "' was trained with observation size " + std::to_string(info_.observation_size) +
                " but this task's settings give " + std::to_string(observation_size) +
                " (observation.neighbours must match)");
  }
  CheckpointLearner loaded = load_checkpoint_learner(file, info_, settings_, archive);
  method_ = std::move(loaded.method);
  learner_ = std::move(loaded.learner);
}

std::vector<float> PolicyController::coordination(int modules, std::uint64_t seed) {
  rng_.seed(mix_seed(seed ^ 0xac7ULL));
  std::vector<float> values(modules);
  noise_.resize(modules);
  method_->begin_episode(values, noise_, rng_);
  return values;
}

void PolicyController::begin_episode(Env& env, std::uint64_t seed) {
  coordination_ = coordination(env.size(), seed);
  env.set_coordination(coordination_);
}

void PolicyController::act(const Env& env, std::span<float> actions) {
  act(env.observations(), deterministic_, actions);
}

void PolicyController::act(std::span<const float> observations, bool deterministic, std::span<float> actions) {
  torch::NoGradGuard no_grad;
  const auto rows = static_cast<long>(observations.size()) / info_.observation_size;
  const torch::Tensor input =
      torch::from_blob(const_cast<float*>(observations.data()), {rows, info_.observation_size});
  const torch::Tensor mean = learner_->actor()->mean(input).contiguous();
  const std::span<const float> mu(mean.data_ptr<float>(), static_cast<std::size_t>(mean.numel()));
  constexpr std::size_t kAct = Env::kActionSize;
  if (deterministic) {
    action_map_.apply(observations, mu, actions);
    return;
  }
  const std::span<const float> log_std(learner_->actor()->log_std().data_ptr<float>(), kAct);
  std::array<float, kAct> clipped;
  for (std::size_t i = 0; i < mu.size() / kAct; ++i) {
    sample_gaussian(mu.subspan(i * kAct, kAct), log_std, rng_, actions.subspan(i * kAct, kAct), clipped);
  }
  action_map_.apply(observations, actions, actions);
}

}  // namespace ffr
