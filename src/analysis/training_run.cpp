#include "analysis/training_run.hpp"

#include <cstdio>
#include <memory>
#include <optional>

#include "analysis/process_group.hpp"
#include "analysis/warm_start.hpp"
#include "learn/policy.hpp"
#include "learn/trainer.hpp"

namespace ffr {
namespace {

/// Runs `set_up` on every process, then agrees on how it went (collective): when it threw
/// Error on some process, every process throws RankFailure with the first such message, so
/// that the command prints it once and no process waits for one that gave up.
template <class Fn>
void set_up_everywhere(const Collective& group, Fn set_up) {
  std::string failure;
  try {
    set_up();
  } catch (const Error& e) {
    failure = e.what();
  }
  std::string first;
  const std::vector<std::string> failures = group.gather(failure);
  for (std::size_t r = 0; r < failures.size() && first.empty(); ++r) {
    if (!failures[r].empty()) first = (r > 0 ? "rank " + std::to_string(r) + ": " : std::string()) + failures[r];
  }
  first = group.broadcast(first);
  if (!first.empty()) throw RankFailure(first);
}

TrainingOutcome train(Trainer& trainer, const std::atomic<bool>& stop, bool show_progress) {
  const bool finished = trainer.run(stop, show_progress);
  return {finished, trainer.iteration()};
}

}  // namespace

TrainingOutcome train_new_run(const RunSettings& settings, std::uint64_t seed, const std::string& dir,
                              ExistingOutput existing, const std::atomic<bool>& stop, bool show_progress,
                              const Collective& group) {
  show_progress = show_progress && group.is_root();
  std::optional<OutputLock> lock;
  std::unique_ptr<Trainer> trainer;
  set_up_everywhere(group, [&] {
    check_divisible(settings.learn, group.size());
    if (group.is_root()) lock.emplace(claim_output_dir(dir, existing, "continue its run with ffr train --resume " + dir));
    trainer = std::make_unique<Trainer>(settings, seed, dir, group);
    if (const std::string& from = settings.learn.init_from; !from.empty()) {
      const InitializedParts parts = trainer->init_from(checkpoint_path(from));
      if (show_progress) {
        std::fprintf(stderr, "initialised from %s: the actor%s%s\n", from.c_str(),
                     parts.critics ? ", the critics" : " (critics fresh: another method)",
                     parts.coordination ? ", the coordination parameters" : "");
      }
    }
    if (const std::string& demos = settings.learn.warm_start; !demos.empty()) {
      const CloningStats c = warm_start_from_file(*trainer, demos);
      if (show_progress) {
        std::fprintf(stderr, "warm start from %s: %ld decisions, action error %.4f -> %.4f\n", demos.c_str(),
                     c.samples, c.loss_before, c.loss_after);
      }
    }
  });
  if (show_progress && group.size() > 1) {
    std::fprintf(stderr, "data-parallel over %d processes: %d worlds each\n", group.size(),
                 settings.learn.worlds / group.size());
  }
  return train(*trainer, stop, show_progress);
}

TrainingOutcome resume_run(const std::string& dir, const std::atomic<bool>& stop, bool show_progress,
                           const Collective& group) {
  show_progress = show_progress && group.is_root();
  std::optional<OutputLock> lock;
  std::unique_ptr<Trainer> trainer;
  set_up_everywhere(group, [&] {
    if (group.is_root()) lock.emplace(claim_output_dir(dir, ExistingOutput::replace));
    trainer = Trainer::resume(dir, group);
    const LearnSettings& l = trainer->settings().learn;
    if (!l.warm_start.empty() && l.warm_start_bc_coef > 0) trainer->set_demonstrations(read_demonstrations(l.warm_start));
  });
  if (show_progress) {
    std::fprintf(stderr, "resuming %s at iteration %d (%lld agent-steps)\n", dir.c_str(), trainer->iteration(),
                 static_cast<long long>(trainer->agent_steps()));
  }
  return train(*trainer, stop, show_progress);
}

}  // namespace ffr
