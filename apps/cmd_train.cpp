#include <csignal>
#include <cstdio>

#include "commands.hpp"
#include "env/error.hpp"
#include "analysis/warm_start.hpp"

namespace ffr::cli {
namespace {

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted.store(true); }

}  // namespace

void add_train(CLI::App& app, Run& run) {
  auto* train = app.add_subcommand("train", "Train a policy (APPO or a baseline) on a task");
  static SettingsOptions options;
  static std::string algo, out, resume, warm_start;
  static double alpha = 0;
  static std::int64_t steps = 0;
  static std::uint64_t seed = 1;
  options.add_to(*train);
  train->add_option("--algo", algo, "appo, ippo1, ippo2, mfppo, copo or fixed-alpha");
  train->add_option("--alpha", alpha, "The frozen alpha of fixed-alpha")->check(CLI::Range(-1.0, 1.0));
  train->add_option("--steps", steps, "Budget in agent-steps")->check(CLI::PositiveNumber);
  train->add_option("--seed", seed, "Run seed")->capture_default_str();
  auto* warm_opt = train->add_option("--warm-start", warm_start,
                                     "Clone these demonstrations (ffr dataset) into the actor before PPO")
                       ->check(CLI::ExistingFile);
  auto* out_opt = train->add_option("--out", out, "Run folder (settings, metrics.csv, checkpoint.pt)");
  auto* resume_opt = train->add_option("--resume", resume, "Continue the run in this folder")->check(CLI::ExistingDirectory);
  out_opt->excludes(resume_opt);
  warm_opt->excludes(resume_opt);
  train->callback([&run, train] {
    run = [train] {
      if (out.empty() && resume.empty()) throw Error("train needs --out (a new run) or --resume (a run folder)");
      std::unique_ptr<Trainer> trainer;
      if (!resume.empty()) {
        trainer = Trainer::resume(resume);
        const LearnSettings& l = trainer->settings().learn;
        if (!l.warm_start.empty() && l.warm_start_bc_coef > 0) trainer->set_demonstrations(read_demonstrations(l.warm_start));
        std::fprintf(stderr, "resuming %s at iteration %d (%lld agent-steps)\n", resume.c_str(), trainer->iteration(),
                     static_cast<long long>(trainer->agent_steps()));
      } else {
        std::vector<std::string> overrides = options.all_overrides();
        if (!algo.empty()) overrides.push_back("learn.algo=" + algo);
        if (train->count("--alpha") > 0) overrides.push_back("learn.alpha=" + std::to_string(alpha));
        if (steps > 0) overrides.push_back("learn.steps=" + std::to_string(steps));
        if (!warm_start.empty()) overrides.push_back("learn.warm_start=" + warm_start);
        trainer = std::make_unique<Trainer>(load_run_settings(options.config, overrides), seed, out);
        if (const std::string& demos = trainer->settings().learn.warm_start; !demos.empty()) {
          const CloningStats c = warm_start_from_file(*trainer, demos);
          std::fprintf(stderr, "warm start from %s: %ld decisions, action error %.4f -> %.4f\n", demos.c_str(),
                       c.samples, c.loss_before, c.loss_after);
        }
      }
      std::signal(SIGINT, on_interrupt);
      std::signal(SIGTERM, on_interrupt);
      const bool finished = trainer->run(interrupted, true);
      const std::string dir = resume.empty() ? out : resume;
      if (!finished) {
        std::fprintf(stderr, "interrupted: checkpoint saved at iteration %d; continue with: ffr train --resume %s\n",
                     trainer->iteration(), dir.c_str());
      }
      std::printf("wrote %s/{settings.json,metrics.csv,checkpoint.pt}\n", dir.c_str());
    };
  });
}

}  // namespace ffr::cli
