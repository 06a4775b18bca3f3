#include "env/batch_env.hpp"

#include <algorithm>
#include <array>

#include "core/error.hpp"
#include "env/observation.hpp"
#include "env/task.hpp"

namespace ffr {

BatchEnv::BatchEnv(std::shared_ptr<const Task> task, const EnvSettings& settings, int worlds, int threads,
                   std::uint64_t seed, int first_world, int total_worlds)
    : observation_size_(ffr::observation_size(settings.observation)),
      seed_(seed),
      first_world_(first_world),
      pool_(std::clamp(threads, 1, std::max(1, worlds))) {
  if (worlds < 1) throw Error("the number of worlds must be at least 1, got " + std::to_string(worlds));
  if (threads < 1) throw Error("the number of threads must be at least 1, got " + std::to_string(threads));
  const int run_worlds = std::max(total_worlds, first_world + worlds);
  std::vector<std::shared_ptr<const Task>> tasks;
  std::vector<EnvSettings> world_settings;
  for (int b = 0; b < worlds; ++b) {
    EnvSettings& own = world_settings.emplace_back(settings);
    own.task.modules = world_modules(settings.task, first_world + b, run_worlds);
    if (own.task.modules == settings.task.modules) {
      tasks.push_back(task);
      own.task.modules = task->size();
      continue;
    }
    tasks.push_back(std::make_shared<const Task>(make_task(own.task, own.world.radius)));
    if (tasks.back()->size() != own.task.modules) {
      throw Error("task.modules_max = " + std::to_string(settings.task.modules_max) + " asks for worlds of " +
                  std::to_string(settings.task.modules) + " to " + std::to_string(settings.task.modules_max) +
                  " modules, but task " + tasks.back()->name + " has " + std::to_string(tasks.back()->size()) +
                  " whatever N is (its shape files fix it)");
    }
  }
  for (const auto& t : tasks) modules_ = std::max(modules_, t->size());
  const std::size_t agents = static_cast<std::size_t>(worlds) * modules_;
  observations_.assign(agents * observation_size_, 0.0f);
  rewards_.assign(agents, 0.0f);
  mean_field_rewards_.assign(agents, 0.0f);
  global_rewards_.assign(worlds, 0.0f);
  dones_.assign(worlds, 0);
  truncations_.assign(worlds, 0);
  active_.assign(agents, 1);
  final_metrics_.resize(worlds);
  episode_index_.assign(worlds, 0);
  envs_.reserve(worlds);
  for (int b = 0; b < worlds; ++b) {
    envs_.emplace_back(tasks[b], world_settings[b]);
    const std::size_t first = static_cast<std::size_t>(b) * modules_;
    const std::size_t n = static_cast<std::size_t>(envs_.back().size());
    envs_.back().attach({std::span(observations_).subspan(first * observation_size_, n * observation_size_),
                         std::span(rewards_).subspan(first, n), std::span(mean_field_rewards_).subspan(first, n)});
  }
  reset();
}

void BatchEnv::reset(std::uint64_t round) {
  pool_.run([this, round](int shard) {
    const int begin = shard * worlds() / pool_.threads(), end = (shard + 1) * worlds() / pool_.threads();
    for (int b = begin; b < end; ++b) {
      episode_index_[b] = round;
      envs_[b].reset(episode_seed(seed_, first_world_ + b, round));
      dones_[b] = truncations_[b] = 0;
      global_rewards_[b] = 0.0f;
      set_active(b);
    }
  });
}

void BatchEnv::step(std::span<const float> actions) {
  if (actions.size() != static_cast<std::size_t>(agents()) * Env::kActionSize) {
    throw Error("expected " + std::to_string(agents() * Env::kActionSize) + " actions, got " +
                std::to_string(actions.size()));
  }
  // Every stepping world's actions are checked before any world steps, so a rejected step
  // leaves the whole batch as it was (a world's own check would stop only that world).
  for (int b = 0; b < worlds(); ++b) {
    if (!envs_[b].done()) envs_[b].check_actions(world_actions(b, actions));
  }
  pool_.run([&](int shard) {
    const int begin = shard * worlds() / pool_.threads(), end = (shard + 1) * worlds() / pool_.threads();
    for (int b = begin; b < end; ++b) step_world(b, actions);
  });
  for (std::uint8_t done : dones_) episodes_finished_ += done;
}

void BatchEnv::step_world(int b, std::span<const float> actions) {
  Env& env = envs_[b];
  if (env.done()) {  // auto-reset off: the world waits for the next reset()
    dones_[b] = truncations_[b] = 0;
    return;
  }
  env.step(world_actions(b, actions));
  global_rewards_[b] = static_cast<float>(env.global_reward());
  dones_[b] = env.done();
  truncations_[b] = env.truncated();
  if (env.done()) {
    final_metrics_[b] = env.metrics();
    if (auto_reset_) restart_world(b);
  }
  set_active(b);
}

void BatchEnv::restart_world(int b) {
  // Env::reset zeroes the rewards it writes into our buffers, but this step's rewards are
  // those of the finished episode's last transition: keep them across the reset.
  const auto first_agent = static_cast<std::ptrdiff_t>(b) * modules_;
  std::array<float, kMaxModules> reward{}, mean_field{};
  std::copy_n(rewards_.begin() + first_agent, modules_, reward.begin());
  std::copy_n(mean_field_rewards_.begin() + first_agent, modules_, mean_field.begin());
  envs_[b].reset(episode_seed(seed_, first_world_ + b, ++episode_index_[b]));
  std::copy_n(reward.begin(), modules_, rewards_.begin() + first_agent);
  std::copy_n(mean_field.begin(), modules_, mean_field_rewards_.begin() + first_agent);
}

void BatchEnv::set_active(int b) {
  const Env& env = envs_[b];
  for (int i = 0; i < modules_; ++i) {
    active_[static_cast<std::size_t>(b) * modules_ + i] =
        i < env.size() && !env.done() && !(env.terminated_modules() & module_bit(i));
  }
}

std::span<const float> BatchEnv::world_actions(int b, std::span<const float> actions) const {
  return actions.subspan(static_cast<std::size_t>(b) * modules_ * Env::kActionSize,
                         static_cast<std::size_t>(envs_[b].size()) * Env::kActionSize);
}

}  // namespace ffr
