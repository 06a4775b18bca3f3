#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/dataset.hpp"
#include "analysis/planning_controller.hpp"
#include "commands.hpp"
#include "env/controller.hpp"
#include "plan/execution.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr dataset`, and the work it does with them.
struct DatasetCommand {
  SettingsOptions options;
  PlanOptions plan_options;
  std::string out, controller_name;
  DatasetOptions dataset_options;
  OverwriteOption overwrite;

  void operator()() const;
};

void DatasetCommand::operator()() const {
  // One file holds one observation size, so the tasks share everything but the task.
  std::vector<EnvSettings> each = options.resolve_each_task();
  const bool scripted = !controller_name.empty();
  if (!scripted) {
    for (EnvSettings& e : each) e = planner_episode_settings(e);
  }
  const EnvSettings& s = each.front();
  const std::unique_ptr<Controller> script = scripted ? make_controller(controller_name) : nullptr;
  const PlanSettings p = plan_options.resolve();
  const OutputLock claim = claim_output_file(out, overwrite.existing());
  std::vector<std::shared_ptr<const Task>> task_list;
  for (const EnvSettings& e : each) task_list.push_back(std::make_shared<const Task>(make_task(e.task, e.world.radius)));
  DatasetOptions o = dataset_options;
  if (scripted) {
    o.planner = controller_name;
    const DatasetStats stats = record_dataset(out, task_list, s, *script, o, true);
    std::printf("controller %s · %d episodes: %d kept (%lld steps), %d dropped for a conflict\n",
                controller_name.c_str(), stats.requested, stats.kept, static_cast<long long>(stats.kept_steps),
                stats.dropped_conflict);
  } else {
    PlanningController controller(p);
    o.planner = p.planner.name;
    o.attributes = {{"plan_settings", nlohmann::json(p).dump()}, {"optimizer", p.optimizer.name}};
    const DatasetStats stats = record_dataset(out, task_list, s, controller, o, true);
    int unsolved = 0;
    for (const PlanResult& r : controller.plans()) unsolved += r.status == PlanStatus::solved ? 0 : 1;
    std::printf("planner %s · %d episodes: %d kept (%lld steps), %d dropped for a conflict; %d plans unsolved\n",
                p.planner.name.c_str(), stats.requested, stats.kept, static_cast<long long>(stats.kept_steps),
                stats.dropped_conflict, unsolved);
  }
  std::printf("wrote %s\n", out.c_str());
}

}  // namespace

void add_dataset(CLI::App& app, Run& run) {
  auto* dataset = app.add_subcommand(
      "dataset", "Record the planner's (or a scripted controller's) executed episodes as demonstrations (HDF5)");
  const auto c = std::make_shared<DatasetCommand>();
  c->options.add_to(*dataset);
  dataset->get_option("--task")->description("Comma-separated tasks, e.g. r2t,r2a,r2phi");
  c->plan_options.add_to(*dataset);
  dataset->add_option("--controller", c->controller_name,
                      "Record this scripted controller instead of the planner: greedy (the warm start's alternative "
                      "to learn.base = greedy)")
      ->excludes("--planner")
      ->excludes("--optimizer");
  dataset->add_option("--episodes", c->dataset_options.episodes, "Episodes per task")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  dataset->add_option("--seed", c->dataset_options.seed, "Run seed (episode e of task k uses a seed derived from it)")
      ->capture_default_str();
  dataset->add_option("--out", c->out, "HDF5 file to write (atomically)")->required();
  c->overwrite.add_to(*dataset);
  dataset->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli
