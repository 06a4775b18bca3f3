#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "env/task.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr task show`, and the work it does with them.
struct TaskShowCommand {
  SettingsOptions options;
  std::string positional;
  bool json = false;

  void operator()() const;
};

/// The task as JSON: every module's start, goal, distance, slot and target parent.
nlohmann::json task_json(const Task& t) {
  nlohmann::json modules = nlohmann::json::array();
  double total = 0;
  for (int i = 0; i < t.size(); ++i) {
    const Vec2& p = t.start.positions[i];
    const Vec2& g = t.goal[i];
    const double d = (g - p).norm();
    total += d * d;
    modules.push_back({{"module", i},
                       {"start", {p.x(), p.y()}},
                       {"goal", {g.x(), g.y()}},
                       {"distance", d},
                       {"slot", t.slot_of_module[i]},
                       {"target_parent", t.target_parent[i] < 0 ? nlohmann::json() : nlohmann::json(t.target_parent[i])}});
  }
  return {{"task", t.name}, {"start", t.start.name}, {"target", t.target.name}, {"modules", modules},
          {"total_squared_distance", total}, {"target_links", t.target_links.edge_count()}};
}

void TaskShowCommand::operator()() const {
  SettingsOptions o = options;
  if (!positional.empty()) o.task = positional;
  const EnvSettings s = o.resolve();
  const nlohmann::json t = task_json(make_task(s.task, s.world.radius));
  if (json) {
    std::printf("%s\n", t.dump(2).c_str());
    return;
  }
  std::printf("task %s: %s -> %s, %zu modules\n", t["task"].get<std::string>().c_str(),
              t["start"].get<std::string>().c_str(), t["target"].get<std::string>().c_str(), t["modules"].size());
  std::printf("%6s %18s %18s %8s %6s %13s\n", "module", "start", "goal", "dist", "slot", "target parent");
  for (const nlohmann::json& m : t["modules"]) {
    const nlohmann::json &p = m["start"], &g = m["goal"];
    std::printf("%6d (%7.3f,%7.3f) (%7.3f,%7.3f) %8.3f %6d %13s\n", m["module"].get<int>(), p[0].get<double>(),
                p[1].get<double>(), g[0].get<double>(), g[1].get<double>(), m["distance"].get<double>(),
                m["slot"].get<int>(), m["target_parent"].is_null() ? "-" : m["target_parent"].dump().c_str());
  }
  std::printf("total squared distance %.4f; target links %d\n", t["total_squared_distance"].get<double>(),
              t["target_links"].get<int>());
}

}  // namespace

void add_task(CLI::App& app, Run& run) {
  CLI::App* task = app.add_subcommand("task", "Inspect tasks");
  task->require_subcommand(1);
  auto* show = task->add_subcommand("show", "Print a task's assignment of modules to target slots");
  const auto c = std::make_shared<TaskShowCommand>();
  show->add_option("name", c->positional, "Task (same as --task)");
  c->options.add_to(*show);
  show->add_flag("--json", c->json, "Print the task as JSON (one object per module) instead of a table");
  show->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli
