#include <cstdio>

#include "analysis/compare.hpp"
#include "commands.hpp"

namespace ffr::cli {

void add_compare(CLI::App& app, Run& run) {
  auto* compare = app.add_subcommand("compare", "Table 1: MC, AT, CR per method and task, with greedy and planner rows");
  static SettingsOptions options;
  static AnalysisOptions ao;
  static CompareOptions co;
  static std::string methods = "appo,ippo1,ippo2,mfppo,copo";
  static std::int64_t steps = 0;
  static bool no_greedy = false;
  options.add_to(*compare);
  compare->get_option("--task")->description("Comma-separated tasks, e.g. r2t,r2a,r2phi");
  ao.add_to(*compare);
  compare->get_option("--out")->description("Output folder: table.{md,csv,png,svg}, manifest.json, evaluations/ (default runs/compare)");
  compare->add_option("--methods", methods, "Comma-separated methods; empty for the references alone")
      ->capture_default_str();
  compare->add_option("--policies", co.policies.policies, "Folder of trained runs named <method>-<task>-s<seed>")
      ->capture_default_str();
  compare->add_option("--seeds", co.policies.seeds, "Policy seeds (runs) per method and task")
      ->delimiter(',')
      ->capture_default_str();
  compare->add_flag("--train-missing", co.policies.train_missing,
                    "Train absent policies (and finish interrupted ones) with the settings given");
  compare->add_option("--steps", steps, "Budget in agent-steps of policies trained here (default learn.steps)")
      ->check(CLI::PositiveNumber);
  compare->add_flag("--no-greedy", no_greedy, "Leave out the greedy controller's rows");
  compare->callback([&run, compare] {
    run = [compare] {
      CompareOptions o = co;
      const std::vector<RunSettings> runs =
          options.resolve_each_run(steps > 0 ? std::vector<std::string>{"learn.steps=" + std::to_string(steps)}
                                             : std::vector<std::string>{});
      for (const RunSettings& r : runs) o.tasks.push_back(r.env);
      o.policies.learn = runs.front().learn;
      o.methods = methods.empty() ? std::vector<std::string>{} : split_list(methods, "--methods");
      o.test = ao.test;
      o.greedy = !no_greedy;
      o.planner = ao.planner();
      o.out = ao.out.empty() ? "runs/compare" : ao.out;
      o.invocation = "ffr compare\n" + compare->config_to_str();
      const CompareResult result = run_compare(o, stop_on_signal(), true);
      if (result.complete) std::printf("%s", compare_markdown(result.rows).c_str());
      report_outcome(result, o.out, "table");
    };
  });
}

}  // namespace ffr::cli
