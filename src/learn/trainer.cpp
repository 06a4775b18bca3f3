#include "learn/trainer.hpp"

#include <dlfcn.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "env/observation.hpp"
#include "learn/checkpoint.hpp"
#include "learn/gae.hpp"
#include "learn/networks.hpp"
#include "learn/step_table.hpp"

namespace ffr {
namespace {

constexpr int kAct = Env::kActionSize;

/// Process r's generator: the run's for the root (so one process trains as it always did),
/// a stream of its own for every other.
Rng process_rng(std::uint64_t seed, int rank) {
  return Rng(mix_seed(seed ^ 0x7ea1ULL ^ (static_cast<std::uint64_t>(rank) * 0x9e3779b97f4a7c15ULL)));
}

}  // namespace

void check_divisible(const LearnSettings& s, int processes) {
  const auto refuse = [&](const char* name, int value) {
    throw Error(std::string(name) + " = " + std::to_string(value) + " does not divide among " +
                std::to_string(processes) + " processes: give a multiple of " + std::to_string(processes) +
                " or another process count");
  };
  if (s.worlds % processes != 0) refuse("learn.worlds", s.worlds);
  if (s.minibatch % processes != 0) refuse("learn.minibatch", s.minibatch);
}

void retain_freed_memory() {
#ifdef __GLIBC__
  // A fixed threshold turns off glibc's adaptive one, which grows only up to the largest
  // block freed so far; 32 MiB is its largest setting. Trimming the heap's top never pays.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

void configure_threads(int torch_threads, int blas_threads) {
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(blas_threads);
  torch::set_num_threads(torch_threads);
}

/// Preallocated rollout storage, [step][agent] row-major; row T holds the bootstrap state.
struct Trainer::Buffers {
  int steps, agents, obs;
  int critic_in;  ///< the critics' input size; 0 when they read `observations`
  // Per step and agent. The states' tables have a step more: the bootstrap state after
  // the rollout's last step.
  StepTable<float> observations, critic_inputs, clipped;  ///< clipped: the executed actions
  StepTable<ModuleMask> neighbours;
  StepTable<float> raw, log_probs, done, valid;  ///< raw: the policy's samples; valid: a sample
  StepTable<float> reward_own, reward_mf, reward_mf_or_own, reward_global;
  // Per agent.
  std::vector<float> noise, coordination;
  std::vector<std::uint8_t> acting;    ///< it acts in the step being taken
  std::vector<long> acting_agents;     ///< the agents that act, in order (capacity: all)
  std::vector<float> returns;          ///< its return so far in this rollout
  std::vector<EpisodeMetrics> finals;  ///< the metrics of every world's ended episode

  Buffers(int t, int a, int o, int c)
      : steps(t), agents(a), obs(o), critic_in(c),
        observations(t + 1, a, o), critic_inputs(t + 1, a, c), clipped(t + 1, a, kAct), neighbours(t + 1, a),
        raw(t, a, kAct), log_probs(t, a), done(t, a), valid(t, a),
        reward_own(t, a), reward_mf(t, a), reward_mf_or_own(t, a), reward_global(t, a),
        noise(a), coordination(a), acting(a), returns(a) {
    acting_agents.reserve(static_cast<std::size_t>(a));
  }

  static constexpr RewardSignal kSignals[] = {RewardSignal::own, RewardSignal::mean_field,
                                              RewardSignal::mean_field_or_own, RewardSignal::global};
  StepTable<float>& rewards(RewardSignal r) {
    switch (r) {
      case RewardSignal::own: return reward_own;
      case RewardSignal::mean_field: return reward_mf;
      case RewardSignal::mean_field_or_own: return reward_mf_or_own;
      case RewardSignal::global: return reward_global;
    }
    return reward_own;
  }
};

Trainer::Trainer(const RunSettings& settings, std::uint64_t seed, std::string dir, const Collective& group)
    : settings_(settings),
      seed_(seed),
      dir_(std::move(dir)),
      group_(group),
      action_map_(settings.learn.base, base_tuning(settings.learn), settings.env),
      rng_(process_rng(seed, group.rank())) {
  validate(settings_.env);
  validate(settings_.learn);
  check_divisible(settings_.learn, group_.size());
  configure_threads(settings_.learn.torch_threads);
  retain_freed_memory();
  torch::manual_seed(seed);
  task_ = std::make_shared<const Task>(make_task(settings_.env.task, settings_.env.world.radius));
  const LearnSettings& l = settings_.learn;
  const int worlds = l.worlds / group_.size();
  env_ = std::make_unique<BatchEnv>(task_, settings_.env, worlds, l.env_threads, seed, group_.rank() * worlds, l.worlds);
  // Sized for the batch's largest N: a module's slot (and APPO's alpha) is its index in its world.
  method_ = make_method(settings_.learn, env_->modules());
  env_->set_auto_reset(false);
  const int obs = env_->observation_size();
  learner_ = std::make_unique<PpoLearner>(l, *method_, obs, method_->critic_input_size(obs), group_);
  buffers_ = std::make_unique<Buffers>(settings_.env.episode.t_max, env_->agents(), obs,
                                       method_->critic_input_is_observation() ? 0 : method_->critic_input_size(obs));
}

Trainer::~Trainer() = default;

bool Trainer::run(const std::atomic<bool>& stop, bool show_progress) {
  // A warm start clones with each process's own generator; the root's networks are the run's.
  learner_->broadcast_parameters();
  if (group_.is_root()) {
    ensure_writable_dir(dir_);
    write_json_atomic(dir_ + "/settings.json", {{"command", "train"},
                                                {"seed", seed_},
                                                {"task", task_->name},
                                                {"modules", env_->modules()},
                                                {"observation_size", env_->observation_size()},
                                                {"processes", group_.size()},
                                                {"settings", run_settings_to_json(settings_)},
                                                {"versions", versions_json()},
                                                {"created", utc_timestamp()}});
  }
  const std::int64_t budget = settings_.learn.steps;
  const int agents = env_->agents() * group_.size();
  // Training spends whole iterations, so a budget below one is rounded up to one.
  const std::int64_t iteration_capacity = static_cast<std::int64_t>(settings_.env.episode.t_max) * agents;
  if (show_progress && agent_steps_ < budget && budget - agent_steps_ < iteration_capacity) {
    std::fprintf(stderr,
                 "train: %lld agent-steps remain of the budget, less than one iteration (up to %lld: t_max %d x %d "
                 "agents); one whole iteration runs\n",
                 static_cast<long long>(budget - agent_steps_), static_cast<long long>(iteration_capacity),
                 settings_.env.episode.t_max, agents);
  }
  Progress progress("train", budget, "agent-steps");
  while (agent_steps_ < budget) {
    const std::optional<nlohmann::json> done = iterate_unless(stop);
    if (!done) break;
    const nlohmann::json& row = *done;
    if (show_progress) {
      char extra[256];
      std::snprintf(extra, sizeof extra, "it %d · return %.2f · MC %.1f · CR %.1f%s", iteration_,
                    row["mean_return"].get<double>(), row["MC"].get<double>(), row["CR"].get<double>(),
                    row.contains("alpha_mean")
                        ? (" · alpha " + std::to_string(row["alpha_mean"].get<double>()).substr(0, 6) + " [" +
                           std::to_string(row["alpha_min"].get<double>()).substr(0, 6) + ", " +
                           std::to_string(row["alpha_max"].get<double>()).substr(0, 6) + "]")
                              .c_str()
                        : "");
      progress.update(agent_steps_, extra);
    }
    if (iteration_ % settings_.learn.checkpoint_every == 0) save_checkpoint();
  }
  save_checkpoint();
  if (show_progress) progress.finish(agent_steps_);
  return agent_steps_ >= budget;
}

void Trainer::set_demonstrations(Demonstrations demos) {
  const long size = demos.observations.dim() == 2 ? demos.observations.size(1) : -1;
  if (size != env_->observation_size()) {
    throw Error("the demonstrations' observation size is " + std::to_string(size) + " but task " + task_->name +
                " observes " + std::to_string(env_->observation_size()) + " values per module");
  }
  demos_ = std::move(demos);
}

InitializedParts Trainer::init_from(const std::string& path) {
  if (iteration_ > 0) throw Error("learn.init_from starts a run; it comes before the first iteration");
  return init_from_checkpoint(path, settings_, *method_, env_->modules(), env_->observation_size(), *learner_);
}

CloningStats Trainer::warm_start(Demonstrations demos) {
  if (iteration_ > 0) throw Error("a warm start comes before the first iteration");
  set_demonstrations(std::move(demos));
  return clone_behaviour(learner_->actor(), demos_, settings_.learn.warm_start_epochs, settings_.learn.minibatch,
                         settings_.learn.warm_start_lr, rng_);
}

nlohmann::json Trainer::iterate() {
  static const std::atomic<bool> never{false};
  return *iterate_unless(never);
}

std::optional<nlohmann::json> Trainer::iterate_unless(const std::atomic<bool>& stop) {
  const auto start = std::chrono::steady_clock::now();
  const Traffic traffic_before = group_.traffic();
  Buffers& buf = *buffers_;
  const Rng at_start = rng_;
  const int used = collect(buf, stop);
  const auto collected = std::chrono::steady_clock::now();
  const int a = buf.agents;
  std::vector<long> keep;
  for (long k = 0; k < static_cast<long>(std::max(used, 0)) * a; ++k) {
    if (buf.valid.row_value(k) > 0) keep.push_back(k);
  }
  std::optional<nlohmann::json> summary = summarise_rollout(buf, used, keep.size());
  if (!summary) {
    rng_ = at_start;
    return std::nullopt;
  }
  nlohmann::json& row = *summary;
  const auto critics = method_->critics();
  const int heads = static_cast<int>(critics.size());

  // The critics' values (one batched pass of each), then GAE per critic.
  const bool shared_input = method_->critic_input_is_observation();
  const torch::Tensor stored_observations =
      torch::from_blob(buf.observations.all().data(), {static_cast<long>(used + 1) * a, buf.obs});
  const torch::Tensor critic_in =
      shared_input ? stored_observations
                   : torch::from_blob(buf.critic_inputs.all().data(), {static_cast<long>(used + 1) * a, buf.critic_in});
  // GAE reads the value of every sample's state and of the state after it; the rows of
  // stopped modules and ended worlds (most rows, once episodes end early) stay at zero.
  std::vector<long> read;
  for (long k = 0; k < static_cast<long>(used + 1) * a; ++k) {
    if ((k < static_cast<long>(used) * a && buf.valid.row_value(k) > 0) || (k >= a && buf.valid.row_value(k - a) > 0)) {
      read.push_back(k);
    }
  }
  const torch::Tensor read_rows = torch::tensor(read, torch::kLong);
  const torch::Tensor read_values = learner_->values(critic_in.index_select(0, read_rows));
  std::vector<float> values(static_cast<std::size_t>(used + 1) * a), advantages(static_cast<std::size_t>(used) * a),
      returns(static_cast<std::size_t>(used) * a);
  const torch::Tensor index = torch::tensor(keep, torch::kLong);
  SampleBatch batch;
  const auto gather = [&](std::vector<float>& from) {
    return torch::from_blob(from.data(), {static_cast<long>(from.size())}).index_select(0, index).clone();
  };
  for (int h = 0; h < heads; ++h) {
    const torch::Tensor v = read_values[h].contiguous();
    const float* computed = v.data_ptr<float>();
    for (std::size_t r = 0; r < read.size(); ++r) values[static_cast<std::size_t>(read[r])] = computed[r];
    const double gamma = critics[h].global_discount ? settings_.learn.gamma_global : settings_.learn.gamma;
    compute_gae(buf.rewards(critics[h].reward).all(), values, buf.done.all(), used, a, gamma, settings_.learn.lambda,
                advantages, returns);
    batch.advantages.push_back(gather(advantages));
    batch.returns.push_back(gather(returns));
    batch.old_values.push_back(gather(values));
  }
  batch.observations = stored_observations.slice(0, 0, static_cast<long>(used) * a).index_select(0, index);
  batch.critic_input =
      shared_input ? batch.observations : critic_in.slice(0, 0, static_cast<long>(used) * a).index_select(0, index);
  batch.raw_actions =
      torch::from_blob(buf.raw.all().data(), {static_cast<long>(used) * a, kAct}).index_select(0, index).clone();
  batch.log_probs =
      torch::from_blob(buf.log_probs.all().data(), {static_cast<long>(used) * a}).index_select(0, index).clone();
  batch.modules = index.remainder(env_->modules());
  batch.noise = torch::from_blob(buf.noise.data(), {a}).index_select(0, index.remainder(a)).clone();

  const LearnSettings& l = settings_.learn;
  const double bc_weight =
      demos_.observations.defined() ? cloning_weight(l.warm_start_bc_coef, l.warm_start_bc_steps, agent_steps_) : 0.0;
  const bool train_actor = iteration_ >= l.critic_warmup;
  const auto update_start = std::chrono::steady_clock::now();
  row.update(learner_->update(batch, rng_, {&demos_, bc_weight}, train_actor));
  row["rollout_seconds"] = std::chrono::duration<double>(collected - start).count();
  row["update_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - update_start).count();
  row["bc_weight"] = bc_weight;
  row.update(method_->stats());
  ++iteration_;
  agent_steps_ += row["samples"].get<std::int64_t>();
  learner_->apply_log_std_schedule(agent_steps_);
  row["log_std"] = learner_->actor()->log_std().mean().item<double>();
  elapsed_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  row["iteration"] = iteration_;
  row["agent_steps"] = agent_steps_;
  row["wall_seconds"] = elapsed_;
  if (group_.size() > 1) {
    const Traffic traffic = group_.traffic();
    const double mine = traffic.seconds - traffic_before.seconds;
    const std::vector<double> every = group_.all_gather(std::span(&mine, 1));
    row["comm_seconds"] = mine;
    row["comm_max_seconds"] = *std::max_element(every.begin(), every.end());
    row["comm_min_seconds"] = *std::min_element(every.begin(), every.end());
    row["comm_bytes"] = traffic.bytes - traffic_before.bytes;
  }
  history_.push_back(row);
  if (group_.is_root()) write_metrics();
  return row;
}

int Trainer::collect(Buffers& buf, const std::atomic<bool>& stop) {
  begin_rollout(buf);
  int t = 0;
  for (; t < buf.steps && any_world_running(); ++t) {
    if (stop.load()) return -1;
    store_state(buf, t);
    sample_actions(buf, t);
    step_worlds(buf, t);
  }
  store_state(buf, t);
  if (method_->critic_input_reads_actions()) {
    // The bootstrap state's neighbours have not acted yet; their mean action there is the
    // policy's mean action, so the critic sees an input like those it was trained on.
    buf.acting_agents.resize(static_cast<std::size_t>(buf.agents));
    std::iota(buf.acting_agents.begin(), buf.acting_agents.end(), 0L);
    const torch::Tensor mean = policy_mean(buf, t, buf.acting_agents);
    action_map_.apply(buf.observations.step(t),
                      std::span<const float>(mean.data_ptr<float>(), static_cast<std::size_t>(mean.numel())),
                      buf.clipped.step(t));
  }
  if (!method_->critic_input_is_observation()) write_critic_inputs(buf, t);
  return t;
}

void Trainer::begin_rollout(Buffers& buf) {
  const int n = env_->modules();
  env_->reset(static_cast<std::uint64_t>(iteration_));
  for (int b = 0; b < env_->worlds(); ++b) {
    const std::span<float> coordination = std::span(buf.coordination).subspan(static_cast<std::size_t>(b) * n, n);
    method_->begin_episode(coordination, std::span(buf.noise).subspan(static_cast<std::size_t>(b) * n, n), rng_);
    env_->env(b).set_coordination(coordination.first(static_cast<std::size_t>(env_->env(b).size())));
  }
  buf.valid.fill(0.0f);
  buf.done.fill(1.0f);
  for (const RewardSignal signal : Buffers::kSignals) buf.rewards(signal).fill(0.0f);
  std::ranges::fill(buf.returns, 0.0f);
  buf.finals.clear();
}

bool Trainer::any_world_running() const {
  for (int b = 0; b < env_->worlds(); ++b) {
    if (!env_->env(b).done()) return true;
  }
  return false;
}

void Trainer::store_state(Buffers& buf, int t) const {
  const int n = env_->modules();
  std::ranges::copy(env_->observations(), buf.observations.step(t).begin());
  for (int b = 0; b < env_->worlds(); ++b) std::ranges::copy(env_->env(b).neighbours(), &buf.neighbours.at(t, b * n));
}

torch::Tensor Trainer::policy_mean(Buffers& buf, int t, std::span<long> agents) const {
  torch::NoGradGuard no_grad;
  const torch::Tensor observations = torch::from_blob(buf.observations.step(t).data(), {buf.agents, buf.obs});
  if (agents.size() == static_cast<std::size_t>(buf.agents)) return learner_->actor()->mean(observations).contiguous();
  const torch::Tensor rows = torch::from_blob(agents.data(), {static_cast<long>(agents.size())}, torch::kLong);
  return learner_->actor()->mean(observations.index_select(0, rows)).contiguous();
}

void Trainer::sample_actions(Buffers& buf, int t) {
  const int a = buf.agents;
  // Only acting modules' actions are executed and learned from. The others hold still
  // (0), and the actor runs on the acting rows alone: late in training, when episodes end
  // early, they are a small part of the rows.
  const std::span<const std::uint8_t> active = env_->active();
  buf.acting_agents.clear();
  for (int k = 0; k < a; ++k) {
    if (active[static_cast<std::size_t>(k)]) buf.acting_agents.push_back(k);
  }
  const torch::Tensor mean = policy_mean(buf, t, buf.acting_agents);
  const std::span<const float> log_std(learner_->actor()->log_std().data_ptr<float>(), kAct);
  std::ranges::fill(buf.raw.step(t), 0.0f);
  for (std::size_t r = 0; r < buf.acting_agents.size(); ++r) {
    const long k = buf.acting_agents[r];
    buf.log_probs.at(t, k) =
        static_cast<float>(sample_gaussian(std::span<const float>(mean.data_ptr<float>() + r * kAct, kAct), log_std,
                                           rng_, buf.raw.row(t, k), buf.clipped.row(t, k)));
  }
  // What the modules execute is the base's action plus the raw sample, clipped; the
  // log-prob stays the policy's own, on the raw sample (SPEC §8).
  action_map_.apply(buf.observations.step(t), buf.raw.step(t), buf.clipped.step(t));
  for (int k = 0; k < a; ++k) {
    if (!active[static_cast<std::size_t>(k)]) std::ranges::fill(buf.clipped.row(t, k), 0.0f);
  }
}

void Trainer::step_worlds(Buffers& buf, int t) {
  const int n = env_->modules();
  // A module-step is a sample when the module acted: its world ran and it had not stopped.
  std::ranges::copy(env_->active(), buf.acting.begin());
  env_->step(buf.clipped.step(t));
  const auto r = env_->rewards(), r_mf = env_->mean_field_rewards(), r_g = env_->global_rewards();
  for (int b = 0; b < env_->worlds(); ++b) {
    const Env& e = env_->env(b);
    if (e.done() && env_->dones()[b] != 0) buf.finals.push_back(env_->final_metrics(b));
    for (int i = 0; i < n; ++i) {
      const int k = b * n + i;
      if (!buf.acting[k]) continue;
      buf.valid.at(t, k) = 1.0f;
      for (const RewardSignal signal : Buffers::kSignals) {
        buf.rewards(signal).at(t, k) = reward_for(signal, r[k], r_mf[k], r_g[b], e.neighbours()[i] != 0);
      }
      buf.returns[k] += r[k];
      const bool module_stopped = (e.terminated_modules() & module_bit(i)) != 0;
      buf.done.at(t, k) = ends_return(e.done(), e.truncated(), module_stopped) ? 1.0f : 0.0f;
    }
  }
}

void Trainer::write_critic_inputs(Buffers& buf, int last) const {
  for (int s = 0; s <= last; ++s) {
    const RolloutState state{buf.observations.step(s), buf.clipped.step(s), buf.neighbours.step(s), buf.obs,
                             env_->modules()};
    for (int k = 0; k < buf.agents; ++k) method_->critic_input(state, k, buf.critic_inputs.row(s, k));
  }
}

std::optional<nlohmann::json> Trainer::summarise_rollout(const Buffers& buf, int steps, std::size_t samples) const {
  // This process's part: stopped, steps, samples, agents, return, episodes, MC, AT, CR sums.
  std::vector<double> mine = {steps < 0 ? 1.0 : 0.0, static_cast<double>(steps), static_cast<double>(samples),
                              static_cast<double>(buf.agents), 0, static_cast<double>(buf.finals.size()), 0, 0, 0};
  for (const float v : buf.returns) mine[4] += v;
  for (const EpisodeMetrics& m : buf.finals) {
    mine[6] += m.congruence;
    mine[7] += m.average_time;
    mine[8] += m.conflict_rate;
  }
  const std::vector<double> all = group_.all_gather(mine);
  std::vector<double> total(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(mine.size()));
  for (std::size_t k = mine.size(); k < all.size(); ++k) {
    double& figure = total[k % mine.size()];
    figure = k % mine.size() == 1 ? std::max(figure, all[k]) : figure + all[k];
  }
  if (total[0] > 0) return std::nullopt;
  const double episodes = total[5];
  const auto per_episode = [&](double sum) { return episodes > 0 ? sum / episodes : 0.0; };
  return nlohmann::json{{"steps", static_cast<int>(total[1])},
                        {"samples", static_cast<std::int64_t>(total[2])},
                        {"mean_return", total[4] / total[3]},
                        {"MC", per_episode(total[6])},
                        {"AT", per_episode(total[7])},
                        {"CR", per_episode(total[8])},
                        {"episodes", static_cast<std::int64_t>(episodes)}};
}

void Trainer::write_metrics() {
  static const char* columns[] = {"iteration", "agent_steps", "wall_seconds", "samples", "steps", "mean_return",
                                  "MC", "AT", "CR", "policy_loss", "value_loss", "approx_kl", "clip_fraction",
                                  "log_std", "meta_weight", "alpha_mean", "alpha_min", "alpha_max", "alpha_abs_mean", "lcf_mean",
                                  "lcf_std", "bc_weight", "rollout_seconds", "update_seconds", "comm_seconds", "comm_min_seconds", "comm_max_seconds", "comm_bytes"};
  std::ostringstream csv;
  if (metrics_rows_ == 0) {
    for (std::size_t c = 0; c < std::size(columns); ++c) csv << (c ? "," : "") << columns[c];
    csv << '\n';
  }
  for (; metrics_rows_ < history_.size(); ++metrics_rows_) {
    const nlohmann::json& row = history_[metrics_rows_];
    for (std::size_t c = 0; c < std::size(columns); ++c) {
      csv << (c ? "," : "");
      if (row.contains(columns[c])) csv << row[columns[c]].dump();
    }
    csv << '\n';
  }
  metrics_csv_ += csv.str();
  write_file_atomic(dir_ + "/metrics.csv", metrics_csv_);
}

void Trainer::save_checkpoint() const {
  std::ostringstream rng;
  rng << rng_;
  const std::vector<std::string> generators = group_.gather(rng.str());
  // The processes step alike only while their networks are equal; a checkpoint would
  // otherwise keep the root's alone, silently.
  const double checksum = group_.size() > 1 ? learner_->parameter_checksum() : 0.0;
  for (const double other : group_.all_gather(std::span(&checksum, 1))) {
    if (other != checksum) {
      throw Error("the processes' networks differ at iteration " + std::to_string(iteration_) +
                  " (the reductions were not bit-identical); the checkpoint is left as it was");
    }
  }
  if (!group_.is_root()) return;
  const CheckpointInfo info{seed_,       iteration_, agent_steps_, elapsed_, env_->observation_size(), env_->modules(),
                            run_settings_to_json(settings_), generators[0], history_,
                            std::vector<std::string>(generators.begin() + 1, generators.end())};
  write_checkpoint(dir_ + "/checkpoint.pt", info, *learner_);
}

std::unique_ptr<Trainer> Trainer::resume(const std::string& dir, const Collective& group) {
  const std::string path = dir + "/checkpoint.pt";
  torch::serialize::InputArchive archive;
  const CheckpointInfo info = read_checkpoint(path, archive);
  const int processes = 1 + static_cast<int>(info.other_rng_states.size());
  if (processes != group.size()) {
    throw Error("'" + path + "' was trained on " + std::to_string(processes) + " process" +
                (processes == 1 ? "" : "es") + " and resumes on as many (this job has " + std::to_string(group.size()) +
                "): " + (processes == 1 ? "run ffr train --resume without mpirun" :
                         "mpirun -np " + std::to_string(processes) + " ffr train --resume " + dir));
  }
  auto trainer = std::make_unique<Trainer>(run_settings_from_json(info.settings), info.seed, dir, group);
  load_learner(path, archive, trainer->learner());
  trainer->iteration_ = info.iteration;
  trainer->agent_steps_ = info.agent_steps;
  trainer->elapsed_ = info.elapsed;
  trainer->history_ = info.history;
  std::istringstream rng(group.rank() == 0 ? info.rng_state : info.other_rng_states[group.rank() - 1]);
  rng >> trainer->rng_;
  if (!rng) throw Error("'" + path + "' is an ffr checkpoint with malformed metadata: its generator state");
  return trainer;
}

}  // namespace ffr
