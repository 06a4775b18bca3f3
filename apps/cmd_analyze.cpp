#include <cstdio>

#include "analysis/generalize.hpp"
#include "analysis/scale.hpp"
#include "analysis/schelling.hpp"
#include "analysis/termination_analysis.hpp"
#include "commands.hpp"
#include "core/file_io.hpp"
#include "learn/learn_settings.hpp"
#include "learn/policy.hpp"

namespace ffr::cli {
namespace {

/// --policies, --method, --seeds, --train-missing and --steps of the analyses of a method's policies.
struct PolicyOptions {
  std::string policies = "runs/curves";
  std::string method = "appo";
  std::vector<std::uint64_t> seeds = {1};
  bool train_missing = false;
  std::int64_t steps = 0;

  void add_to(CLI::App& command) {
    command.add_option("--policies", policies, "Folder of trained runs named <method>-<task>-s<seed>")
        ->capture_default_str();
    command.add_option("--method", method, "The method whose policies are analysed")
        ->check(names_of<Algorithm>())
        ->capture_default_str();
    command.add_option("--seeds", seeds, "Policy seeds (runs)")->delimiter(',')->capture_default_str();
    command.add_flag("--train-missing", train_missing,
                     "Train absent policies (and finish interrupted ones) with the settings given");
    command.add_option("--steps", steps, "Budget in agent-steps of policies trained here (default learn.steps)")
        ->check(CLI::PositiveNumber);
  }

  /// The environment and learner of --config, --set (learn.* included, as for ffr train),
  /// the dedicated settings flags and --steps.
  RunSettings run_settings(const SettingsOptions& settings) const {
    return settings.resolve_run([this](LearnSettings& learn) {
      if (steps > 0) learn.steps = steps;
    });
  }
  PolicySource source(const LearnSettings& learn) const {
    return {policies, parse_name<Algorithm>("--method:", method), seeds, train_missing, learn, {}};
  }
};

std::string invocation(const CLI::App& command) { return "ffr analyze " + command.get_name() + "\n" + command.config_to_str(); }

/// The fields every analysis of one task's policies takes from the command line.
template <class Options>
void resolve_policy_analysis(Options& o, const CLI::App& command, const SettingsOptions& settings,
                             const PolicyOptions& po, const AnalysisOptions& ao) {
  const RunSettings run = po.run_settings(settings);
  o.env = run.env;
  o.policy = po.source(run.learn);
  o.test = ao.test;
  o.planner = ao.planner();
  o.out = ao.out_or(command.get_name(), o.env.task.name);
  o.invocation = invocation(command);
}

/// The flags of `ffr analyze schelling`, and the work it does with them.
struct SchellingCommand {
  SettingsOptions options;
  AnalysisOptions ao;
  SchellingOptions so;
  std::int64_t steps = 0;
  CLI::App* command = nullptr;

  void operator()() const;
};

void SchellingCommand::operator()() const {
  SchellingOptions o = so;
  o.base = options.resolve_run([this](LearnSettings& learn) {
    if (steps > 0) learn.steps = steps;
  });
  o.test = ao.test;
  o.planner = ao.planner();
  o.out = ao.out_or("schelling", o.base.env.task.name);
  o.invocation = invocation(*command);
  const SchellingResult result = run_schelling(o, stop_on_signal(), true);
  if (result.complete) std::printf("%s", schelling_csv(result.rows).c_str());
  report_outcome(result, o.out, "schelling");
}

void add_schelling(CLI::App& analyze, Run& run) {
  auto* schelling = analyze.add_subcommand("schelling", "Schelling diagram: a module's payoff as cooperator and defector");
  const auto c = std::make_shared<SchellingCommand>();
  c->command = schelling;
  c->ao.test.episodes = 50;
  c->options.add_to(*schelling);
  c->ao.add_to(*schelling);
  schelling->add_option("--from", c->so.from, "Folder with fixed-alpha1-<task>-s<seed> and fixed-alpha-1-<task>-s<seed> runs")
      ->check(CLI::ExistingDirectory);
  schelling->add_option("--seeds,--seed", c->so.seeds, "Run seeds of the policy pairs, pooled in the diagram")
      ->delimiter(',')
      ->capture_default_str();
  schelling->add_option("--steps", c->steps, "Budget of each policy in agent-steps (default learn.steps)")
      ->check(CLI::PositiveNumber);
  schelling->callback([&run, c] { run = [c] { (*c)(); }; });
}

/// The flags of `ffr analyze generalize`, and the work it does with them.
struct GeneralizeCommand {
  SettingsOptions options;
  AnalysisOptions ao;
  PolicyOptions po;
  std::string train, tests, holdout = "data/tasks/holdout";
  std::vector<std::string> given;
  std::vector<int> test_modules;
  CLI::App* command = nullptr;

  void operator()() const;
  /// --policy mode: the test sets of every --test task, on the first policy's settings.
  std::vector<TestSet> given_test_sets() const;
};

std::vector<TestSet> GeneralizeCommand::given_test_sets() const {
  const EnvSettings base = options.resolve_over_policy(checkpoint_path(given.front()));
  std::vector<TestSet> sets;
  for (const std::string& name : split_list(tests, "--test")) {
    if (name == "holdout") {
      for (TestSet& set : holdout_test_sets(base, holdout)) sets.push_back(std::move(set));
      continue;
    }
    SettingsOptions each = options;
    each.task = name;
    for (const int modules : test_modules.empty() ? std::vector<int>{base.task.modules} : test_modules) {
      each.modules = modules;
      EnvSettings env = base;
      each.apply(env);
      validate(env);
      sets.push_back(single_test_set(env));
    }
  }
  return sets;
}

void GeneralizeCommand::operator()() const {
  GeneralizeOptions o;
  if (given.empty()) {
    SettingsOptions each = options;
    each.task = train;
    const RunSettings trained = po.run_settings(each);
    o.train = trained.env;
    o.policy = po.source(trained.learn);
    for (const std::string& name : split_list(tests, "--test")) {
      each.task = name;
      o.tests.push_back(single_test_set(po.run_settings(each).env));
    }
    o.planner = ao.planner();
  } else {
    o.given = given;
    o.tests = given_test_sets();
    o.planner.enabled = false;
  }
  o.test = ao.test;
  o.out = ao.out_or("generalize", given.empty() ? o.train.task.name : folder_name(given.front()));
  o.invocation = invocation(*command);
  const GeneralizeResult result = run_generalize(o, stop_on_signal(), true);
  if (result.complete) std::printf("%s", generalize_csv(result).c_str());
  report_outcome(result, o.out, "generalize");
}

void add_generalize(CLI::App& analyze, Run& run) {
  auto* generalize = analyze.add_subcommand(
      "generalize", "Policies tested on tasks they were not trained on: a method's, or given run folders");
  const auto c = std::make_shared<GeneralizeCommand>();
  c->command = generalize;
  c->options.add_to(*generalize);
  generalize->remove_option(generalize->get_option("--task"));
  c->ao.add_to(*generalize);
  c->po.add_to(*generalize);
  auto* train = generalize->add_option("--train", c->train, "The task the method's policies were trained on, e.g. r2t");
  auto* given = generalize->add_option(
      "--policy", c->given,
      "A run folder tested as it is, on any number of modules, beside greedy (repeatable: its seeds, pooled)");
  generalize->add_option("--test", c->tests,
                         "Comma-separated test tasks, e.g. r2a,r2phi; with --policy also holdout (the held-out pairs)")
      ->required();
  auto* test_modules = generalize->add_option("--test-modules", c->test_modules,
                                              "With --policy: the numbers of modules of each named test task, "
                                              "e.g. 12,20,48 (default --modules, else the policy's)")
                           ->delimiter(',')
                           ->check(CLI::Range(1, 64));
  auto* holdout = generalize->add_option("--holdout", c->holdout, "With --policy: the held-out benchmark's folder")
                      ->capture_default_str();
  generalize->callback([&run, c, generalize, train, given, test_modules, holdout] {
    if ((train->count() > 0) == (given->count() > 0)) {
      throw CLI::ValidationError("--train/--policy", "give one: --train for a method's policies, --policy for run folders");
    }
    // Each mode's own flags are refused in the other, rather than silently ignored.
    const std::vector<std::string> train_only = {"--policies", "--method", "--seeds", "--train-missing", "--steps",
                                                 "--planner", "--optimizer", "--param", "--plan-config", "--plan-set",
                                                 "--planner-episodes"};
    if (given->count() > 0) {
      for (const std::string& flag : train_only) {
        if (generalize->get_option(flag)->count() > 0) {
          throw CLI::ValidationError(flag, "applies to --train; --policy tests the given run folders beside greedy");
        }
      }
    } else {
      for (const CLI::Option* flag : {test_modules, holdout}) {
        if (flag->count() > 0) throw CLI::ValidationError(flag->get_name(), "applies to --policy only");
      }
    }
    run = [c] { (*c)(); };
  });
}

/// The flags of `ffr analyze termination`, and the work it does with them.
struct TerminationCommand {
  SettingsOptions options;
  AnalysisOptions ao;
  PolicyOptions po;
  TerminationOptions to;
  CLI::App* command = nullptr;

  void operator()() const;
};

void TerminationCommand::operator()() const {
  TerminationOptions o = to;
  resolve_policy_analysis(o, *command, options, po, ao);
  const TerminationResult result = run_termination(o, stop_on_signal(), true);
  if (result.complete) std::printf("%s", termination_csv(result.rows).c_str());
  report_outcome(result, o.out, "termination");
}

void add_termination(CLI::App& analyze, Run& run) {
  auto* termination = analyze.add_subcommand("termination", "MC against a fixed termination step, and the distributed criterion");
  const auto c = std::make_shared<TerminationCommand>();
  c->command = termination;
  c->options.add_to(*termination);
  c->ao.add_to(*termination);
  c->po.add_to(*termination);
  termination->add_option("--steps-list", c->to.fixed_steps, "Comma-separated fixed episode lengths in control steps")
      ->delimiter(',')
      ->capture_default_str();
  termination->callback([&run, c] { run = [c] { (*c)(); }; });
}

/// The flags of `ffr analyze scale`, and the work it does with them.
struct ScaleCommand {
  SettingsOptions options;
  AnalysisOptions ao;
  PolicyOptions po;
  ScaleOptions so;
  CLI::App* command = nullptr;

  void operator()() const;
};

void ScaleCommand::operator()() const {
  ScaleOptions o = so;
  resolve_policy_analysis(o, *command, options, po, ao);
  const ScaleResult result = run_scale(o, stop_on_signal(), true);
  if (result.complete) std::printf("%s", scale_csv(result.rows).c_str());
  report_outcome(result, o.out, "scale");
}

void add_scale(CLI::App& analyze, Run& run) {
  auto* scale = analyze.add_subcommand("scale", "A method's policies with more or fewer modules, and modules failing or joining");
  const auto c = std::make_shared<ScaleCommand>();
  c->command = scale;
  c->options.add_to(*scale);
  c->ao.add_to(*scale);
  c->po.add_to(*scale);
  // --modules is the list of test sizes here; the policies' size is task.modules (--set).
  scale->remove_option(scale->get_option("--modules"));
  scale->add_option("--modules", c->so.modules, "Comma-separated module counts at the start of the test episodes")
      ->delimiter(',')
      ->capture_default_str();
  scale->add_option("--remove", c->so.remove, "Also test with this many modules failing mid-episode")->check(CLI::NonNegativeNumber);
  scale->add_option("--add", c->so.add, "Also test with this many modules joining mid-episode")->check(CLI::NonNegativeNumber);
  scale->add_option("--at", c->so.at_step, "Control step of the failure or joining")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  scale->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace

void AnalysisOptions::add_to(CLI::App& command) {
  command.add_option("--episodes", test.episodes, "Test episodes per policy (deterministic actions)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  command.add_option("--eval-seed", test.seed, "Seed of the test episodes")->capture_default_str();
  command.add_flag("--no-planner", no_planner, "Leave out the planner's reference");
  command.add_option("--planner-episodes", planner_episodes, "Planned episodes for the reference")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  plan.add_to(command);
  command.add_option("--out", out, "Output folder (default runs/<analysis>-<task>)");
}

PlannerReference AnalysisOptions::planner() const { return {!no_planner, planner_episodes, plan.resolve()}; }

std::string AnalysisOptions::out_or(const std::string& analysis, const std::string& task) const {
  return out.empty() ? "runs/" + analysis + "-" + task : out;
}

void add_analyze(CLI::App& app, Run& run) {
  auto* analyze = app.add_subcommand("analyze", "Analyses of trained policies: schelling, generalize, scale, termination");
  analyze->require_subcommand(1);
  add_schelling(*analyze, run);
  add_generalize(*analyze, run);
  add_scale(*analyze, run);
  add_termination(*analyze, run);
}

}  // namespace ffr::cli
