#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/compare.hpp"
#include "analysis/process_group.hpp"
#include "commands.hpp"
#include "env/file_io.hpp"
#include "env/run_info.hpp"

namespace ffr::cli {

void add_compare(CLI::App& app, Run& run) {
  auto* compare = app.add_subcommand("compare", "Table 1: MC, AT, CR per method and task, with the planner's row");
  static SettingsOptions options;
  static PlanOptions plan_options;
  static std::string methods = "appo,ippo1,ippo2,mfppo,copo", policies = "runs/curves", out;
  static std::vector<std::uint64_t> seeds = {1};
  static CompareOptions co;
  static bool no_planner = false;
  options.add_to(*compare);
  compare->get_option("--task")->description("Comma-separated tasks, e.g. r2t,r2a,r2phi");
  plan_options.add_to(*compare);
  compare->add_option("--methods", methods, "Comma-separated methods; empty for the planner alone")
      ->capture_default_str();
  compare->add_option("--policies", policies, "Folder of trained runs named <method>-<task>-s<seed>")
      ->capture_default_str();
  compare->add_option("--seeds", seeds, "Policy seeds (runs) per method and task")->delimiter(',')->capture_default_str();
  compare->add_option("--episodes", co.episodes, "Test episodes per policy seed")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  compare->add_option("--planner-episodes", co.planner_episodes, "Planned episodes per task")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  compare->add_option("--eval-seed", co.eval_seed, "Seed of the test episodes")->capture_default_str();
  compare->add_flag("--train-missing", co.train_missing, "Train absent policies with the default settings");
  compare->add_flag("--no-planner", no_planner, "Leave out the planner's row");
  compare->add_option("--out", out, "Output folder: table.md, table.csv, manifest.json");
  compare->callback([&run] {
    run = [] {
      const std::vector<EnvSettings> tasks = options.resolve_each_task();
      CompareOptions o = co;
      o.methods = methods.empty() ? std::vector<std::string>{} : split_list(methods, "--methods");
      o.seeds = seeds;
      o.policies = policies;
      o.plan = plan_options.resolve();
      o.planner = !no_planner;
      if (!out.empty()) ensure_writable_dir(out);
      const std::vector<CompareRow> rows = run_compare(tasks, o, true);
      if (!ProcessGroup::world().is_root()) return;  // an MPI rank: its trainings are done
      const std::string markdown = compare_markdown(rows);
      std::printf("%s", markdown.c_str());
      if (out.empty()) return;
      nlohmann::json task_settings = nlohmann::json::array();
      for (const EnvSettings& s : tasks) task_settings.push_back(s);
      const nlohmann::json manifest = {
          {"command", "compare"},       {"methods", o.methods},     {"policies", o.policies},
          {"seeds", o.seeds},           {"episodes", o.episodes},   {"planner_episodes", o.planner_episodes},
          {"eval_seed", o.eval_seed},   {"planner", o.planner},     {"plan_settings", o.plan},
          {"settings", task_settings},  {"versions", versions_json()}, {"created", utc_timestamp()}};
      write_file_atomic(out + "/table.md", markdown);
      write_file_atomic(out + "/table.csv", compare_csv(rows));
      write_file_atomic(out + "/manifest.json", manifest.dump(2) + "\n");
      std::printf("wrote %s/{table.md,table.csv,manifest.json}\n", out.c_str());
    };
  });
}

}  // namespace ffr::cli
