#include "learn/ppo.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "learn/actor_score.hpp"

namespace ffr {
namespace {

bool exact_meta_gradient(MetaEstimator estimator, const Method& method) {
  return estimator == MetaEstimator::exact || (estimator == MetaEstimator::automatic && method.per_sample_meta_gradient());
}

void copy_parameters(const torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  const auto source = from.parameters();
  auto target = to.parameters();
  for (std::size_t k = 0; k < source.size(); ++k) target[k].copy_(source[k]);
}

bool residual(const LearnSettings& s) { return s.base != BaseController::none; }

std::vector<double> initial_log_std(const LearnSettings& s) {
  if (residual(s)) return {s.residual_log_std_init, s.residual_log_std_init, s.residual_link_log_std_init};
  return {s.log_std_init, s.log_std_init, s.link_log_std_init};
}

/// A residual correction starts at exactly zero, so the untrained policy is its base.
double actor_out_gain(const LearnSettings& s) { return residual(s) ? 0.0 : 0.01; }

/// Calls fn(j, indices) for minibatch j of each of `epochs` shuffled passes over this
/// process's samples, cut into the shared plan's minibatches (empty past its samples).
template <class Fn>
void for_each_minibatch(const MinibatchPlan& plan, int epochs, Rng& rng, Fn fn) {
  const long n = plan.local_samples();
  for (int epoch = 0; epoch < epochs; ++epoch) {
    const torch::Tensor order = permutation(n, rng);
    for (long j = 0; j < plan.count(); ++j) {
      fn(j, order.slice(0, std::min(n, j * plan.size), std::min(n, (j + 1) * plan.size)));
    }
  }
}

/// The moments of `x` over every process: each process's, merged in rank order.
Moments global_moments(const torch::Tensor& x, const Collective& group) {
  const Moments mine = moments_of(x);
  if (group.size() == 1) return mine;
  const std::vector<double> all = group.all_gather(std::array{mine.count, mine.mean, mine.m2});
  Moments total{all[0], all[1], all[2]};
  for (std::size_t r = 3; r < all.size(); r += 3) total = merge(total, {all[r], all[r + 1], all[r + 2]});
  return total;
}

/// Sums `tensors` (float) elementwise over the processes in place, through one flat buffer.
void sum_over_processes(const std::vector<torch::Tensor>& tensors, const Collective& group, std::vector<float>& flat) {
  if (group.size() == 1) return;
  std::size_t size = 0;
  for (const torch::Tensor& t : tensors) size += static_cast<std::size_t>(t.numel());
  flat.resize(size);
  std::size_t at = 0;
  for (const torch::Tensor& t : tensors) {
    torch::from_blob(flat.data() + at, t.sizes()).copy_(t);
    at += static_cast<std::size_t>(t.numel());
  }
  group.sum(flat);
  at = 0;
  for (const torch::Tensor& t : tensors) {
    torch::NoGradGuard no_grad;
    t.copy_(torch::from_blob(flat.data() + at, t.sizes()));
    at += static_cast<std::size_t>(t.numel());
  }
}

/// The gradients of `parameters`, summed over the processes (a process whose minibatch
/// was empty gives zeros).
void sum_gradients(const std::vector<torch::Tensor>& parameters, const Collective& group, std::vector<float>& flat) {
  if (group.size() == 1) return;
  std::vector<torch::Tensor> grads;
  grads.reserve(parameters.size());
  for (torch::Tensor p : parameters) {
    if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
    grads.push_back(p.grad());
  }
  sum_over_processes(grads, group, flat);
}

}  // namespace

torch::Tensor clipped_surrogate_terms(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                      const torch::Tensor& advantages, double clip) {
  const torch::Tensor ratio = torch::exp(log_probs - old_log_probs);
  const torch::Tensor clipped = torch::clamp(ratio, 1.0 - clip, 1.0 + clip);
  return -torch::min(ratio * advantages, clipped * advantages);
}

torch::Tensor clipped_surrogate_loss(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                     const torch::Tensor& advantages, double clip) {
  return clipped_surrogate_terms(log_probs, old_log_probs, advantages, clip).mean();
}

Standardized standardize(const torch::Tensor& x, const Collective& group) {
  if (group.size() == 1) {
    const double mean = x.numel() > 0 ? x.mean().item<double>() : 0.0;
    const double std = x.numel() > 1 ? std::max(x.std().item<double>(), 1e-4) : 1.0;
    return {(x - mean) / std, mean, std};
  }
  const Moments m = global_moments(x, group);
  const double std = m.count > 1 ? std::max(std::sqrt(m.m2 / (m.count - 1)), 1e-4) : 1.0;
  return {(x - m.mean) / std, m.mean, std};
}

MinibatchPlan::MinibatchPlan(long local_samples, int minibatch, const Collective& group)
    : size(minibatch / group.size()) {
  const double mine = static_cast<double>(local_samples);
  for (const double n : group.all_gather(std::span(&mine, 1))) samples.push_back(static_cast<long>(n));
  rank = group.rank();
}

long MinibatchPlan::count() const {
  long most = 0;
  for (const long n : samples) most = std::max(most, (n + size - 1) / size);
  return most;
}

long MinibatchPlan::rows(long j) const {
  long total = 0;
  for (const long n : samples) total += std::clamp(n - j * size, 0L, size);
  return total;
}

torch::Tensor permutation(long n, Rng& rng) {
  std::vector<long> order(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) order[k] = k;
  for (long k = n - 1; k > 0; --k) {
    const auto j = static_cast<long>(rng() % static_cast<std::uint64_t>(k + 1));
    std::swap(order[k], order[j]);
  }
  return torch::tensor(order, torch::kLong);
}

PpoLearner::PpoLearner(const LearnSettings& settings, Method& method, int observation_size, int critic_input_size,
                       const Collective& group)
    : s_(settings),
      method_(method),
      group_(group),
      exact_meta_gradient_(exact_meta_gradient(settings.meta_estimator, method)),
      actor_(observation_size, settings.hidden, settings.layers, initial_log_std(settings),
             actor_out_gain(settings)) {
  for (std::size_t k = 0; k < method.critics().size(); ++k) {
    critics_.emplace_back(critic_input_size, 1, settings.hidden, settings.layers, 1.0);
    normalizers_.emplace_back();
  }
  optimizer_ = std::make_unique<torch::optim::Adam>(network_parameters(),
                                                    torch::optim::AdamOptions(settings.lr).eps(settings.adam_eps));
  const auto coordination = method.coordination_parameters();
  if (!coordination.empty()) {
    meta_optimizer_ = std::make_unique<torch::optim::Adam>(coordination, torch::optim::AdamOptions(settings.meta_lr));
  }
}

std::vector<torch::Tensor> PpoLearner::network_parameters() const {
  std::vector<torch::Tensor> all = actor_->parameters();
  for (const Mlp& c : critics_) {
    const auto p = c->parameters();
    all.insert(all.end(), p.begin(), p.end());
  }
  return all;
}

torch::Tensor PpoLearner::values(const torch::Tensor& critic_input) {
  torch::NoGradGuard no_grad;
  const long rows = critic_input.size(0);
  torch::Tensor values = torch::empty({static_cast<long>(critics_.size()), rows});
  // In chunks of a minibatch: a whole rollout's hidden activations would not stay in cache.
  for (long first = 0; first < rows; first += s_.minibatch) {
    const torch::Tensor chunk = critic_input.slice(0, first, std::min(rows, first + s_.minibatch));
    for (std::size_t k = 0; k < critics_.size(); ++k) {
      values[static_cast<long>(k)].slice(0, first, first + chunk.size(0)).copy_(
          normalizers_[k].denormalize(critics_[k]->forward(chunk).squeeze(-1)));
    }
  }
  return values;
}

nlohmann::json PpoLearner::update(const SampleBatch& b, Rng& rng, const CloningTerm& cloning, bool train_actor) {
  const int heads = static_cast<int>(critics_.size());
  const MinibatchPlan plan(b.size(), s_.minibatch, group_);
  Standardized policy_advantage;
  {
    torch::NoGradGuard no_grad;
    policy_advantage = standardize(method_.policy_advantage({b.advantages, b.modules, b.noise}), group_);
  }
  std::vector<torch::Tensor> targets(heads), old_values(heads);
  for (int k = 0; k < heads; ++k) {
    normalizers_[k].update(global_moments(b.returns[k], group_));
    targets[k] = normalizers_[k].normalize(b.returns[k]);
    old_values[k] = normalizers_[k].normalize(b.old_values[k]);
  }
  Actor old_actor(static_cast<int>(b.observations.size(1)), s_.hidden, s_.layers, initial_log_std(s_));
  copy_parameters(*actor_, *old_actor);

  // Each network is clipped on its own (SPEC §8): a joint norm would shrink the actor's
  // step in proportion to how many critics a method has.
  std::vector<std::vector<torch::Tensor>> per_network = {actor_->parameters()};
  for (const Mlp& c : critics_) per_network.push_back(c->parameters());
  // A frozen actor gets no gradient at all, so Adam leaves it (and its moments) as they are.
  std::vector<torch::Tensor> trained;
  for (std::size_t k = train_actor ? 0 : 1; k < per_network.size(); ++k) {
    trained.insert(trained.end(), per_network[k].begin(), per_network[k].end());
  }
  // Each figure is the mean over the minibatch's rows of every process; `share` is this
  // process's part of them.
  double policy_loss_sum = 0, value_loss_sum = 0, kl_sum = 0, clipped_sum = 0;
  for_each_minibatch(plan, s_.epochs, rng, [&](long j, const torch::Tensor& idx) {
    optimizer_->zero_grad();
    const double share = static_cast<double>(idx.size(0)) / static_cast<double>(plan.rows(j));
    if (idx.size(0) > 0) {
      const torch::Tensor old_log_probs = b.log_probs.index_select(0, idx);
      const torch::Tensor observations = b.observations.index_select(0, idx);
      const torch::Tensor log_probs =
          gaussian_log_prob(actor_->mean(observations), actor_->log_std(), b.raw_actions.index_select(0, idx));
      const torch::Tensor policy_loss =
          clipped_surrogate_loss(log_probs, old_log_probs, policy_advantage.values.index_select(0, idx), s_.clip);
      const torch::Tensor critic_input =
          b.critic_input.is_same(b.observations) ? observations : b.critic_input.index_select(0, idx);
      torch::Tensor value_loss = torch::zeros({});
      for (int k = 0; k < heads; ++k) {
        const torch::Tensor v = critics_[k]->forward(critic_input).squeeze(-1);
        const torch::Tensor v_old = old_values[k].index_select(0, idx);
        const torch::Tensor target = targets[k].index_select(0, idx);
        const torch::Tensor v_clipped = v_old + (v - v_old).clamp(-s_.value_clip, s_.value_clip);
        value_loss = value_loss + torch::max((v - target).pow(2), (v_clipped - target).pow(2)).mean();
      }
      torch::Tensor loss = s_.value_coef * value_loss;
      if (train_actor) loss = loss + policy_loss - s_.entropy_coef * gaussian_entropy(actor_->log_std());
      if (train_actor && cloning.weight > 0) {
        const long rows = cloning.demos->observations.size(0);
        std::vector<long> picked(static_cast<std::size_t>(idx.size(0)));
        for (long& row : picked) row = static_cast<long>(rng() % static_cast<std::uint64_t>(rows));
        loss = loss + cloning.weight * cloning_error(actor_, *cloning.demos, torch::tensor(picked, torch::kLong));
      }
      if (group_.size() > 1) loss = loss * share;
      loss.backward();
      torch::NoGradGuard no_grad;
      const torch::Tensor log_ratio = log_probs.detach() - old_log_probs;
      kl_sum += share * ((log_ratio.exp() - 1) - log_ratio).mean().item<double>();
      clipped_sum += share * ((log_ratio.exp() - 1).abs() > s_.clip).to(torch::kFloat).mean().item<double>();
      policy_loss_sum += share * policy_loss.item<double>();
      value_loss_sum += share * value_loss.item<double>();
    }
    sum_gradients(trained, group_, reduce_buffer_);
    for (const auto& parameters : per_network) torch::nn::utils::clip_grad_norm_(parameters, s_.max_grad_norm);
    optimizer_->step();
  });
  const double minibatches = static_cast<double>(plan.count() * s_.epochs);
  const std::vector<double> sums = sum_in_rank_order({policy_loss_sum, value_loss_sum, kl_sum, clipped_sum});
  nlohmann::json stats = {{"policy_loss", sums[0] / minibatches},
                          {"value_loss", sums[1] / minibatches},
                          {"approx_kl", sums[2] / minibatches},
                          {"clip_fraction", sums[3] / minibatches},
                          {"log_std", actor_->log_std().mean().item<double>()}};
  const int global = method_.global_critic();
  if (train_actor && meta_optimizer_ && s_.meta_epochs > 0 && global >= 0) {
    stats.update(meta_step(b, plan, policy_advantage, standardize(b.advantages[global], group_).values, old_actor, rng));
  }
  return stats;
}

std::vector<double> PpoLearner::sum_in_rank_order(const std::vector<double>& mine) const {
  if (group_.size() == 1) return mine;
  const std::vector<double> all = group_.all_gather(mine);
  std::vector<double> total(mine.size(), 0.0);
  for (std::size_t k = 0; k < all.size(); ++k) total[k % mine.size()] += all[k];
  return total;
}

nlohmann::json PpoLearner::meta_step(const SampleBatch& b, const MinibatchPlan& plan,
                                     const Standardized& policy_advantage, const torch::Tensor& global_advantage,
                                     Actor& old_actor, Rng& rng) {
  // SPEC §8.1. With g_J = -grad L_new(theta_{k+1}) and s_t = <g_J, grad log pi_old(a_t|o_t)>,
  // the coordination parameters descend -mean(w_t A^coord_t): w_t = s_t for the exact
  // estimator, w_t = mean(s) = -<g_new, g_old> (CoPO's factorised c) otherwise. Both actors
  // stay fixed during the meta epochs, so their scores are factored once for the batch and
  // each minibatch's g_J and s_t are a few matrix products over its rows.
  const ActorScore new_score(actor_, b.observations, b.raw_actions);
  const ActorScore old_score(old_actor, b.observations, b.raw_actions);
  // Each sample's slope dl_t / dlog pi_new(a_t|o_t) in L_new = mean(l_t), so that a
  // minibatch's grad L_new is sum_t (slope_t / |minibatch|) grad log pi_new(a_t|o_t).
  const torch::Tensor new_log_probs = new_score.log_probs().clone().requires_grad_();
  const torch::Tensor slope = torch::autograd::grad(
      {clipped_surrogate_terms(new_log_probs, b.log_probs, global_advantage, s_.clip).sum()}, {new_log_probs})[0];
  const std::vector<torch::Tensor> coordination = method_.coordination_parameters();
  double weight_sum = 0;
  for_each_minibatch(plan, s_.meta_epochs, rng, [&](long j, const torch::Tensor& idx) {
    // Under data parallelism g_J, the factorised weight and the loss are over the minibatch's
    // rows of every process: each process sums its part.
    const double rows = static_cast<double>(plan.rows(j)), share = static_cast<double>(idx.size(0)) / rows;
    ActorScore::Direction g_objective = new_score.weighted_sum(idx, slope.index_select(0, idx) / -rows);
    std::vector<torch::Tensor> parts = g_objective.weights;
    parts.insert(parts.end(), g_objective.biases.begin(), g_objective.biases.end());
    parts.push_back(g_objective.log_std);
    sum_over_processes(parts, group_, reduce_buffer_);
    torch::Tensor weights = old_score.inner_products(idx, g_objective);
    if (!exact_meta_gradient_) {
      torch::Tensor mean = group_.size() == 1 ? weights.mean() : (weights.sum() / rows).reshape({1});
      sum_over_processes({mean}, group_, reduce_buffer_);
      weights = mean.reshape({}).expand_as(weights);
    }
    meta_optimizer_->zero_grad();
    if (idx.size(0) > 0) {
      std::vector<torch::Tensor> advantages;
      for (const torch::Tensor& a : b.advantages) advantages.push_back(a.index_select(0, idx));
      const torch::Tensor modules = b.modules.index_select(0, idx), noise = b.noise.index_select(0, idx);
      const torch::Tensor coordinated =
          (method_.policy_advantage({advantages, modules, noise}) - policy_advantage.mean) / policy_advantage.std;
      torch::Tensor loss = -(weights * coordinated).mean();
      if (group_.size() > 1) loss = loss * share;
      loss.backward();
      weight_sum += share * weights.mean().item<double>();
    }
    sum_gradients(coordination, group_, reduce_buffer_);
    meta_optimizer_->step();
  });
  const double minibatches = static_cast<double>(plan.count() * s_.meta_epochs);
  return {{"meta_weight", minibatches > 0 ? sum_in_rank_order({weight_sum})[0] / minibatches : 0.0}};
}

double PpoLearner::parameter_checksum() const {
  double sum = 0;
  // Weighted by position, so that two parameters swapping values still shows.
  for (const torch::Tensor& p : network_parameters()) {
    const torch::Tensor flat = p.detach().to(torch::kDouble).flatten();
    sum += (flat * torch::arange(1, flat.numel() + 1, torch::kDouble)).sum().item<double>();
  }
  for (const ValueNormalizer& n : normalizers_) sum += n.mean() + n.variance();
  for (const torch::Tensor& c : method_.coordination_parameters()) sum += c.detach().to(torch::kDouble).sum().item<double>();
  return sum;
}

void PpoLearner::broadcast_parameters() {
  if (group_.size() == 1) return;
  torch::NoGradGuard no_grad;
  for (torch::Tensor p : network_parameters()) {
    reduce_buffer_.resize(static_cast<std::size_t>(p.numel()));
    torch::from_blob(reduce_buffer_.data(), p.sizes()).copy_(p);
    group_.broadcast(reduce_buffer_);
    p.copy_(torch::from_blob(reduce_buffer_.data(), p.sizes()));
  }
}

void PpoLearner::apply_log_std_schedule(std::int64_t agent_steps) {
  if (s_.log_std_decay_steps <= 0) return;
  const double progress = std::min(1.0, static_cast<double>(agent_steps) / static_cast<double>(s_.log_std_decay_steps));
  std::vector<float> ceiling;
  for (const double start : initial_log_std(s_)) {
    ceiling.push_back(static_cast<float>(start + (std::min(start, s_.log_std_final) - start) * progress));
  }
  torch::NoGradGuard no_grad;
  torch::Tensor log_std = actor_->log_std();
  log_std.clamp_max_(torch::tensor(ceiling));
}

void PpoLearner::save(torch::serialize::OutputArchive& archive) const {
  const auto put = [&](const std::string& key, const auto& saveable) {
    torch::serialize::OutputArchive sub;
    saveable.save(sub);
    archive.write(key, sub);
  };
  put("actor", *actor_);
  for (std::size_t k = 0; k < critics_.size(); ++k) {
    put("critic" + std::to_string(k), *critics_[k]);
    archive.write("normalizer" + std::to_string(k), normalizers_[k].state());
  }
  put("optimizer", *optimizer_);
  const auto coordination = method_.coordination_parameters();
  for (std::size_t k = 0; k < coordination.size(); ++k)
    archive.write("coordination" + std::to_string(k), coordination[k]);
  if (meta_optimizer_) put("meta_optimizer", *meta_optimizer_);
}

void PpoLearner::load(torch::serialize::InputArchive& archive) {
  const auto get = [&](const std::string& key, auto& loadable) {
    torch::serialize::InputArchive sub;
    archive.read(key, sub);
    loadable.load(sub);
  };
  get("actor", *actor_);
  for (std::size_t k = 0; k < critics_.size(); ++k) {
    get("critic" + std::to_string(k), *critics_[k]);
    torch::Tensor state;
    archive.read("normalizer" + std::to_string(k), state);
    normalizers_[k].load_state(state);
  }
  get("optimizer", *optimizer_);
  auto coordination = method_.coordination_parameters();
  for (std::size_t k = 0; k < coordination.size(); ++k) {
    torch::Tensor value;
    archive.read("coordination" + std::to_string(k), value);
    torch::NoGradGuard no_grad;
    coordination[k].copy_(value);
  }
  if (meta_optimizer_) get("meta_optimizer", *meta_optimizer_);
}

}  // namespace ffr
