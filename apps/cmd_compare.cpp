#include <cstdio>

#include "analysis/compare.hpp"
#include "commands.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr compare`, and the work it does with them.
struct CompareCommand {
  SettingsOptions options;
  AnalysisOptions ao;
  CompareOptions co;
  std::string methods = "appo,ippo1,ippo2,mfppo,copo";
  std::int64_t steps = 0;
  bool no_greedy = false;
  CLI::App* command = nullptr;

  void operator()() const;
};

void CompareCommand::operator()() const {
  CompareOptions o = co;
  const std::vector<RunSettings> runs = options.resolve_each_run([this](LearnSettings& learn) {
    if (steps > 0) learn.steps = steps;
  });
  for (const RunSettings& r : runs) o.tasks.push_back(r.env);
  o.policies.learn = runs.front().learn;
  if (!methods.empty()) {
    for (const std::string& name : split_list(methods, "--methods")) o.methods.push_back(parse_name<Algorithm>("--methods:", name));
  }
  o.test = ao.test;
  o.greedy = !no_greedy;
  o.planner = ao.planner();
  o.out = ao.out.empty() ? "runs/compare" : ao.out;
  o.invocation = "ffr compare\n" + command->config_to_str();
  const CompareResult result = run_compare(o, stop_on_signal(), true);
  if (result.complete) std::printf("%s", compare_markdown(result.rows).c_str());
  report_outcome(result, o.out, "table");
}

}  // namespace

void add_compare(CLI::App& app, Run& run) {
  auto* compare = app.add_subcommand("compare", "Table 1: MC, AT, CR per method and task, with greedy and planner rows");
  const auto c = std::make_shared<CompareCommand>();
  c->command = compare;
  c->options.add_to(*compare);
  compare->get_option("--task")->description("Comma-separated tasks, e.g. r2t,r2a,r2phi");
  c->ao.add_to(*compare);
  compare->get_option("--out")->description("Output folder: table.{md,csv,png,svg}, manifest.json, evaluations/ (default runs/compare)");
  compare->add_option("--methods", c->methods, "Comma-separated methods; empty for the references alone")
      ->capture_default_str();
  compare->add_option("--policies", c->co.policies.policies, "Folder of trained runs named <method>-<task>-s<seed>")
      ->capture_default_str();
  compare->add_option("--seeds", c->co.policies.seeds, "Policy seeds (runs) per method and task")
      ->delimiter(',')
      ->capture_default_str();
  auto* train_missing = compare->add_flag("--train-missing", c->co.policies.train_missing,
                                          "Train absent policies (and finish interrupted ones) with the settings given");
  compare->add_option("--init-from", c->co.policies.init_from,
                      "Start each policy trained here from FOLDER/<method>-<task>-s<seed> (a curriculum, e.g. from a "
                      "smaller N)")
      ->type_name("FOLDER")
      ->check(CLI::ExistingDirectory)
      ->needs(train_missing);
  compare->add_option("--steps", c->steps, "Budget in agent-steps of policies trained here (default learn.steps)")
      ->check(CLI::PositiveNumber);
  compare->add_flag("--no-greedy", c->no_greedy, "Leave out the greedy controller's rows");
  compare->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli
