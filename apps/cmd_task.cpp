#include <cstdio>

#include "commands.hpp"
#include "env/task.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr task show`, and the work it does with them.
struct TaskShowCommand {
  SettingsOptions options;
  std::string positional;

  void operator()() const;
};

void TaskShowCommand::operator()() const {
  SettingsOptions o = options;
  if (!positional.empty()) o.task = positional;
  const EnvSettings s = o.resolve();
  const Task t = make_task(s.task, s.world.radius);
  std::printf("task %s: %s -> %s, %d modules\n", t.name.c_str(), t.start.name.c_str(), t.target.name.c_str(),
              t.size());
  std::printf("%6s %18s %18s %8s %6s %13s\n", "module", "start", "goal", "dist", "slot", "target parent");
  double total = 0;
  for (int i = 0; i < t.size(); ++i) {
    const Vec2& p = t.start.positions[i];
    const Vec2& g = t.goal[i];
    const double d = (g - p).norm();
    total += d * d;
    std::printf("%6d (%7.3f,%7.3f) (%7.3f,%7.3f) %8.3f %6d %13s\n", i, p.x(), p.y(), g.x(), g.y(), d,
                t.slot_of_module[i],
                t.target_parent[i] < 0 ? "-" : std::to_string(t.target_parent[i]).c_str());
  }
  std::printf("total squared distance %.4f; target links %d\n", total, t.target_links.edge_count());
}

}  // namespace

void add_task(CLI::App& app, Run& run) {
  CLI::App* task = app.add_subcommand("task", "Inspect tasks");
  task->require_subcommand(1);
  auto* show = task->add_subcommand("show", "Print a task's assignment of modules to target slots");
  const auto c = std::make_shared<TaskShowCommand>();
  show->add_option("name", c->positional, "Task (same as --task)");
  c->options.add_to(*show);
  show->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli
