#include "env/env.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "env/observation.hpp"
#include "env/reward.hpp"

namespace ffr {

Env::Env(std::shared_ptr<const Task> task, const EnvSettings& settings)
    : task_(std::move(task)),
      settings_(settings),
      termination_mode_(settings.episode.termination),
      observation_size_(ffr::observation_size(settings.observation)) {
  const int n = size();
  if (settings_.faults.dead_motor_module >= n) {
    throw Error("setting 'faults.dead_motor_module' = " + std::to_string(settings_.faults.dead_motor_module) +
                " is not a module of this " + std::to_string(n) + "-module task");
  }
  owned_.assign(static_cast<std::size_t>(n) * (observation_size_ + 2), 0.0f);
  const std::span<float> all(owned_);
  out_ = {all.first(static_cast<std::size_t>(n) * observation_size_),
          all.subspan(static_cast<std::size_t>(n) * observation_size_, n),
          all.subspan(static_cast<std::size_t>(n) * (observation_size_ + 1), n)};
  positions_.resize(n);
  previous_positions_.resize(n);
  velocities_.resize(n);
  sensed_.resize(n);
  neighbours_.resize(n);
  latch_strain_.assign(n, 0.0);
  coordination_.assign(n, 0.0f);
  events_.reserve(256);
  step_collisions_.reserve(static_cast<std::size_t>(4) * n);
  reset(0);
}

Env::~Env() = default;
Env::Env(Env&&) noexcept = default;

void Env::attach(const EnvOutput& output) {
  std::copy(out_.observations.begin(), out_.observations.end(), output.observations.begin());
  std::copy(out_.rewards.begin(), out_.rewards.end(), output.rewards.begin());
  std::copy(out_.mean_field_rewards.begin(), out_.mean_field_rewards.end(), output.mean_field_rewards.begin());
  out_ = output;
  owned_.clear();
  owned_.shrink_to_fit();
}

void Env::set_coordination(std::span<const float> values) {
  if (values.size() != coordination_.size()) {
    throw Error("expected " + std::to_string(coordination_.size()) + " coordination inputs (one per module), got " +
                std::to_string(values.size()));
  }
  std::copy(values.begin(), values.end(), coordination_.begin());
  for (int i = 0; i < size(); ++i) {
    out_.observations[static_cast<std::size_t>(i) * observation_size_ + obs::kCoordination] = coordination_[i];
  }
  // Set after a reset (Controller::begin_episode): the frame of this step is what it sees.
  if (record_ != nullptr && !record_->frames.empty() && record_->frames.back().step == step_) {
    record_->frames.back().coordination = coordination_;
  }
}

void Env::record_into(EpisodeRecord* record) {
  record_ = record;
  if (record_ == nullptr) return;
  record_->task = task_->name;
  record_->radius = settings_.world.radius;
  record_->dt = settings_.world.dt;
  record_->goals = task_->goal;
  record_->target_parents = task_->target_parent;
  record_->frames.clear();
  record_->events.clear();
  record_frame();
}

void Env::reset(std::uint64_t seed) {
  rng_.seed(seed);
  if (is_task_family(settings_.task)) {
    // Every draw has the module count of the first, so the buffers sized for it still fit.
    task_ = std::make_shared<const Task>(draw_task(settings_.task, settings_.world.radius, seed));
  }
  Configuration start = task_->start;
  const double jitter = settings_.task.jitter;
  for (Vec2& p : start.positions) {
    p.x() += uniform(rng_, -jitter, jitter);
    p.y() += uniform(rng_, -jitter, jitter);
  }
  world_ = std::make_unique<World>(settings_.world, start);
  step_ = 0;
  done_ = terminated_ = false;
  global_reward_ = 0;
  causes_ = step_causes_ = step_break_holders_ = 0;
  events_.clear();
  std::fill(latch_strain_.begin(), latch_strain_.end(), 0.0);
  initial_links_ = world_->links();
  termination_.reset(size());
  completion_.reset(size());
  std::fill(out_.rewards.begin(), out_.rewards.end(), 0.0f);
  std::fill(out_.mean_field_rewards.begin(), out_.mean_field_rewards.end(), 0.0f);
  sense();
  completion_.update(0, complete_modules(positions_, links(), *task_, settings_.episode.tau));
  if (record_ != nullptr) {
    record_->seed = seed;
    record_into(record_);
  }
}

void Env::check_actions(std::span<const float> actions) const {
  const int n = size();
  if (actions.size() != static_cast<std::size_t>(n) * kActionSize) {
    throw Error("expected " + std::to_string(n * kActionSize) + " actions (" + std::to_string(n) +
                " modules x " + std::to_string(kActionSize) + "), got " + std::to_string(actions.size()));
  }
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < kActionSize; ++c) {
      if (!std::isfinite(actions[kActionSize * i + c])) {
        throw Error("action " + std::to_string(c) + " of module " + std::to_string(i) + " at step " +
                    std::to_string(step_ + 1) + " is not a finite number");
      }
    }
  }
}

void Env::step(std::span<const float> actions) {
  if (done_) return;
  // Checked before anything changes, so a rejected step leaves the episode as it was.
  check_actions(actions);
  const int n = size();
  ++step_;
  step_causes_ = step_break_holders_ = 0;
  const LinkGraph links_before = world_->links();
  previous_positions_ = positions_;
  const ModuleMask stopped = termination_.terminated();
  const auto& faults = settings_.faults;

  // Link actions first, in module order, each judged on the topology its predecessors left.
  for (int i = 0; i < n; ++i) {
    if (!(stopped & module_bit(i))) apply_link_action(i, actions[kActionSize * i + 2]);
  }
  for (int i = 0; i < n; ++i) {
    const bool dead = i == faults.dead_motor_module && step_ >= faults.dead_motor_step;
    if ((stopped & module_bit(i)) || dead) world_->set_motor(i, 0.0, 0.0);
    else world_->set_motor(i, actions[kActionSize * i], actions[kActionSize * i + 1]);
  }

  step_collisions_.clear();
  world_->step(step_, settings_.conflicts.collision_speed * settings_.world.v_max, step_collisions_);
  for (const ConflictEvent& e : step_collisions_) log_conflict(e.kind, e.cause, e.other);

  if (faults.latch_break_force > 0) {
    // Read before the breaks below release the latches that gave way.
    for (int i = 0; i < n; ++i) latch_strain_[i] = world_->latch_force(i) / faults.latch_break_force;
    // Who struck which component is judged on the links as they were when struck.
    const LinkGraph struck = world_->links();
    for (int i = 0; i < n; ++i) {
      if (world_->latch_force(i) <= faults.latch_break_force) continue;
      const LinkGraph before = world_->links();
      const int parent = world_->parent(i);
      world_->release(i);
      if (is_disintegration(before, world_->links(), i)) {
        const int cause = impact_cause(struck, i);
        log_conflict(ConflictKind::disintegration, cause, parent);
        if (cause == i) step_break_holders_ |= module_bit(parent);  // pulled apart, not struck
      }
    }
  }

  sense();
  const ModuleMask complete = complete_modules(positions_, links(), *task_, settings_.episode.tau);
  completion_.update(step_, complete);
  StepCharges charges{.conflict_causes = step_causes_, .break_holders = step_break_holders_,
                      .away = ~complete & first_modules(n), .latch_strain = {}};
  if (faults.latch_break_force > 0) charges.latch_strain = latch_strain_;
  global_reward_ = write_rewards(links_before, links(), task_->target_links, initial_links_, previous_positions_,
                                 positions_, task_->goal, neighbours_, charges, settings_.reward, out_.rewards,
                                 out_.mean_field_rewards);

  switch (termination_mode_) {
    case TerminationMode::distributed:
      termination_.step(parents(), local_ok(), faults.message_loss, rng_);
      terminated_ = termination_.all_terminated();
      break;
    case TerminationMode::global: terminated_ = mask_count(complete) == n; break;
    case TerminationMode::fixed: terminated_ = step_ >= settings_.episode.fixed_steps; break;
  }
  done_ = terminated_ || step_ >= settings_.episode.t_max;
  if (record_ != nullptr) {
    record_frame();
    if (done_) {
      record_->events = events_;
      record_->metrics = metrics();
    }
  }
}

void Env::apply_link_action(int i, float command) {
  const int parent = world_->parent(i);
  if (command > 0.5f) {
    // Candidates: touching modules not yet linked to i; the target parent first, else the
    // one closest to i's goal (SPEC §1). Children are excluded: {i, child} is an edge already.
    const int target_parent = task_->target_parent[i];
    int chosen = -1;
    double best = 0;
    for (int j = 0; j < size(); ++j) {
      if (j == i || links().linked(i, j) || !world_->touching(i, j)) continue;
      if (j == target_parent) { chosen = j; break; }
      const double d = (positions_[j] - task_->goal[i]).squaredNorm();
      if (chosen < 0 || d < best) { chosen = j; best = d; }
    }
    if (chosen < 0) return;
    const LinkGraph before = links();
    world_->release(i);
    if (is_closure(links(), task_->target_links, i, chosen)) log_conflict(ConflictKind::closure, i, chosen);
    world_->latch(i, chosen);
    if (parent >= 0 && is_disintegration(before, links(), i)) log_conflict(ConflictKind::disintegration, i, parent);
  } else if (command < -0.5f && parent >= 0) {
    const LinkGraph before = links();
    world_->release(i);
    if (is_disintegration(before, links(), i)) log_conflict(ConflictKind::disintegration, i, parent);
  }
}

void Env::log_conflict(ConflictKind kind, int cause, int other) {
  events_.push_back({step_, kind, cause, other});
  causes_ |= module_bit(cause);
  step_causes_ |= module_bit(cause);
}

int Env::impact_cause(const LinkGraph& struck, int broken) const {
  // SPEC §1: the break is the hitter's doing when a collision of this step involved the
  // component the broken latch held together (struck from outside, or one of its own
  // members hitting); otherwise the latch simply gave way under its own module's pull.
  const ModuleMask component = struck.component(broken);
  for (const ConflictEvent& e : step_collisions_) {
    if (component & (module_bit(e.other) | module_bit(e.cause))) return e.cause;
  }
  return broken;
}

void Env::sense() {
  const int n = size();
  const double noise = settings_.faults.sensor_noise;
  for (int i = 0; i < n; ++i) {
    positions_[i] = world_->position(i);
    velocities_[i] = world_->velocity(i);
    sensed_[i] = positions_[i];
    if (noise > 0) sensed_[i] += Vec2(standard_normal(rng_), standard_normal(rng_)) * noise;
  }
  neighbour_masks(positions_, settings_.observation.sensing_radius, neighbours_);
  const SensedState state{sensed_, velocities_, parents(), task_->goal, task_->target_parent, coordination_, latch_strain_};
  write_observations(state, settings_.observation, settings_.episode.tau, out_.observations);
}

void Env::record_frame() {
  record_->frames.push_back({step_, positions_, {parents().begin(), parents().end()}, terminated_modules(), velocities_,
                             {out_.rewards.begin(), out_.rewards.end()}, coordination_});
}

ModuleMask Env::local_ok() const {
  ModuleMask ok = 0;
  for (int i = 0; i < size(); ++i) {
    const bool placed = (positions_[i] - task_->goal[i]).norm() <= settings_.episode.tau;
    if (placed && world_->parent(i) == task_->target_parent[i]) ok |= module_bit(i);
  }
  return ok;
}

EpisodeMetrics Env::metrics() const {
  const Congruence c = congruence(positions_, links(), *task_, settings_.episode.tau);
  EpisodeMetrics m;
  m.congruence = c.score;
  m.geometric = c.geometric;
  m.topological = c.topological;
  m.average_time = completion_.average_time(settings_.world.dt);
  m.conflict_rate = 100.0 * mask_count(causes_) / size();
  m.completed = completion_.completed();
  m.conflicts = static_cast<int>(events_.size());
  m.steps = step_;
  m.terminated = terminated_;
  return m;
}

}  // namespace ffr
