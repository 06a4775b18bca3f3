#include "analysis/training_run.hpp"

#include <cstdio>
#include <memory>

#include "analysis/warm_start.hpp"
#include "learn/policy.hpp"
#include "learn/trainer.hpp"

namespace ffr {
namespace {

TrainingOutcome train(Trainer& trainer, const std::atomic<bool>& stop, bool show_progress) {
  const bool finished = trainer.run(stop, show_progress);
  return {finished, trainer.iteration()};
}

}  // namespace

TrainingOutcome train_new_run(const RunSettings& settings, std::uint64_t seed, const std::string& dir,
                              ExistingOutput existing, const std::atomic<bool>& stop, bool show_progress) {
  const OutputLock lock = claim_output_dir(dir, existing, "continue its run with ffr train --resume " + dir);
  Trainer trainer(settings, seed, dir);
  if (const std::string& from = settings.learn.init_from; !from.empty()) {
    const InitializedParts parts = trainer.init_from(checkpoint_path(from));
    if (show_progress) {
      std::fprintf(stderr, "initialised from %s: the actor%s%s\n", from.c_str(),
                   parts.critics ? ", the critics" : " (critics fresh: another method)",
                   parts.coordination ? ", the coordination parameters" : "");
    }
  }
  if (const std::string& demos = settings.learn.warm_start; !demos.empty()) {
    const CloningStats c = warm_start_from_file(trainer, demos);
    if (show_progress) {
      std::fprintf(stderr, "warm start from %s: %ld decisions, action error %.4f -> %.4f\n", demos.c_str(), c.samples,
                   c.loss_before, c.loss_after);
    }
  }
  return train(trainer, stop, show_progress);
}

TrainingOutcome resume_run(const std::string& dir, const std::atomic<bool>& stop, bool show_progress) {
  const OutputLock lock = claim_output_dir(dir, ExistingOutput::replace);
  const std::unique_ptr<Trainer> trainer = Trainer::resume(dir);
  const LearnSettings& l = trainer->settings().learn;
  if (!l.warm_start.empty() && l.warm_start_bc_coef > 0) trainer->set_demonstrations(read_demonstrations(l.warm_start));
  if (show_progress) {
    std::fprintf(stderr, "resuming %s at iteration %d (%lld agent-steps)\n", dir.c_str(), trainer->iteration(),
                 static_cast<long long>(trainer->agent_steps()));
  }
  return train(*trainer, stop, show_progress);
}

}  // namespace ffr
