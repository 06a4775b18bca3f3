#include "render/scenes.hpp"

#include <algorithm>
#include <cstdio>
#include <span>

#include "render/output.hpp"

namespace ffr {
namespace {

const char* const kDot = " \u00b7 ";

void check_links(std::span<const int> parents, std::size_t modules, const std::string& what,
                 const std::string& path) {
  if (parents.size() != modules) {
    throw_render_error(path, what + " has " + std::to_string(parents.size()) + " parent entries for " +
                                 std::to_string(modules) + " modules");
  }
  for (std::size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] == kNoParent || (parents[i] >= 0 && static_cast<std::size_t>(parents[i]) < modules)) continue;
    throw_render_error(path, what + ": module " + std::to_string(i) + " has parent " +
                                 std::to_string(parents[i]) + ", which is not a module");
  }
}

// Seconds with as few decimals as the value needs, but at least one: "3.0", "1.25".
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", t);
  std::string s = text;
  while (s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s;
}

/// Sets the conflict bits of every module that caused one of `events` at or before `step`.
void ring_conflict_causes(Scene& scene, std::span<const ConflictEvent> events, int step) {
  for (const ConflictEvent& event : events) {
    if (event.step > step) continue;
    if (scene.conflicts.empty()) scene.conflicts.resize(scene.positions.size());
    scene.conflicts[event.cause] |= static_cast<std::uint8_t>(1U << static_cast<unsigned>(event.kind));
  }
}

}  // namespace

void check_options(const RenderOptions& options, const std::string& path) {
  if (options.pixels_per_unit <= 0) {
    throw_render_error(path, "pixels_per_unit must be positive, not " + std::to_string(options.pixels_per_unit));
  }
  if (!(options.margin >= 0)) throw_render_error(path, "margin must not be negative");
  if (options.gif_stride < 1) {
    throw_render_error(path, "gif_stride must be at least 1, not " + std::to_string(options.gif_stride));
  }
  if (options.gif_delay_cs < 0 || options.gif_delay_cs > 65535) {
    throw_render_error(path, "gif_delay_cs must be in 0..65535, not " + std::to_string(options.gif_delay_cs));
  }
}

Scene configuration_scene(const Configuration& config, const std::string& path) {
  check_links(config.parents, config.positions.size(), "configuration '" + config.name + "'", path);
  Scene scene;
  scene.radius = config.radius;
  scene.positions = config.positions;
  scene.parents = config.parents;
  return scene;
}

void check_episode(const EpisodeRecord& episode, const std::string& path) {
  if (episode.frames.empty()) throw_render_error(path, "episode has no frames");
  const std::size_t n = episode.goals.size();
  if (n > static_cast<std::size_t>(kMaxModules)) {
    throw_render_error(path, "episode has " + std::to_string(n) + " modules, more than " + std::to_string(kMaxModules));
  }
  check_links(episode.target_parents, n, "episode target", path);
  for (const RecordedFrame& frame : episode.frames) {
    const std::string what = "frame at step " + std::to_string(frame.step);
    if (frame.positions.size() != n) {
      throw_render_error(path, what + " has " + std::to_string(frame.positions.size()) + " positions for " +
                                   std::to_string(n) + " modules");
    }
    check_links(frame.parents, n, what, path);
  }
  for (const ConflictEvent& event : episode.events) {
    if (event.cause < 0 || static_cast<std::size_t>(event.cause) >= n) {
      throw_render_error(path, "conflict at step " + std::to_string(event.step) + " names module " +
                                   std::to_string(event.cause) + " of " + std::to_string(n));
    }
  }
}

const RecordedFrame& frame_at_step(const EpisodeRecord& episode, int step, const std::string& path) {
  const auto by_step = [](const RecordedFrame& a, const RecordedFrame& b) { return a.step < b.step; };
  const auto found = std::find_if(episode.frames.begin(), episode.frames.end(),
                                  [step](const RecordedFrame& f) { return f.step == step; });
  if (found != episode.frames.end()) return *found;
  const auto [first, last] = std::minmax_element(episode.frames.begin(), episode.frames.end(), by_step);
  throw_render_error(path, "episode has no step " + std::to_string(step) + " (steps " + std::to_string(first->step) +
                               ".." + std::to_string(last->step) + ")");
}

Scene frame_scene(const EpisodeRecord& episode, const RecordedFrame& frame, std::string caption) {
  Scene scene;
  scene.radius = episode.radius;
  scene.positions = frame.positions;
  scene.parents = frame.parents;
  scene.terminated = frame.terminated;
  scene.goals = episode.goals;
  scene.target_parents = episode.target_parents;
  scene.caption = std::move(caption);
  ring_conflict_causes(scene, episode.events, frame.step);
  return scene;
}

Scene env_scene(const Env& env, std::string caption) {
  const Task& task = env.task();
  Scene scene;
  scene.radius = task.start.radius;
  scene.positions = env.positions();
  scene.parents = env.parents();
  scene.terminated = env.terminated_modules();
  scene.goals = task.goal;
  scene.target_parents = task.target_parent;
  scene.caption = std::move(caption);
  ring_conflict_causes(scene, env.events(), env.step_count());
  return scene;
}

std::string step_caption(int step, double dt) {
  return "step " + std::to_string(step) + kDot + "t = " + seconds(step * dt) + " s";
}

std::string episode_title(const EpisodeRecord& episode) {
  const std::string task = episode.task.empty() ? "episode" : episode.task;
  return task + kDot + "seed " + std::to_string(episode.seed) + kDot + std::to_string(episode.size()) + " modules";
}

}  // namespace ffr
