#include "render/viewer.hpp"

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "render/colours.hpp"
#include "render/panel.hpp"
#include "render/viewer_page.hpp"

namespace ffr {
namespace {

std::string hex(colours::Rgb c) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string s = "#";
  for (std::uint8_t v : {c.r, c.g, c.b}) {
    s += digits[v >> 4];
    s += digits[v & 15];
  }
  return s;
}

nlohmann::json style(const colours::ModuleStyle& s) { return {{"fill", hex(s.fill)}, {"outline", hex(s.outline)}}; }

/// The film strips' colours, so that a module looks the same in a GIF and in the page,
/// and the few that only the page draws.
nlohmann::json palette() {
  return {{"background", hex(colours::background)},
          {"target_slot", hex(colours::target_slot)},
          {"target_link", hex(colours::target_link)},
          {"latch", hex(colours::latch)},
          {"moving", style(colours::moving)},
          {"at_goal", style(colours::at_goal)},
          {"terminated", style(colours::terminated)},
          {"collision", hex(colours::collision)},
          {"disintegration", hex(colours::disintegration)},
          {"closure", hex(colours::closure)},
          {"trail", hex({200, 215, 230})},
          {"selection", hex({20, 20, 20})},
          {"coordination_low", hex({230, 220, 60})},
          {"coordination_high", hex({120, 40, 160})},
          {"few_conflicts", hex({250, 175, 120})}};
}

/// JSON text that a script element holds verbatim: '<' cannot start "</script>" or
/// "<!--", and '&' and '>' go too, so no HTML parser reads markup into it. Each of them can
/// only occur inside a JSON string, where \uXXXX is the same character.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void check_viewer_runs(const std::vector<ViewerRun>& runs) {
  if (runs.empty() || runs.front().episodes.empty()) {
    throw Error("there is no episode to show" + (runs.empty() ? "" : " in " + runs.front().source));
  }
  const ViewerRun& first = runs.front();
  for (const ViewerRun& run : runs) {
    if (run.episodes.size() != first.episodes.size()) {
      throw Error(run.source + " has " + std::to_string(run.episodes.size()) + " episodes and " + first.source + " " +
                  std::to_string(first.episodes.size()) + ": side by side needs as many of each");
    }
    for (std::size_t k = 0; k < run.episodes.size(); ++k) {
      const EpisodeRecord& e = run.episodes[k];
      const EpisodeRecord& reference = first.episodes[k];
      const std::string which = run.episodes.size() > 1 ? " (episode " + std::to_string(k) + ")" : "";
      if (e.task != reference.task || e.size() != reference.size()) {
        throw Error("episodes of different tasks cannot play side by side: " + run.source + which + " plays " +
                    e.task + " with " + std::to_string(e.size()) + " modules, " + first.source + " " +
                    reference.task + " with " + std::to_string(reference.size()));
      }
      if (e.goals != reference.goals || e.target_parents != reference.target_parents) {
        throw Error("episodes of different tasks cannot play side by side: " + run.source + which + " and " +
                    first.source + " both play " + e.task + ", but to different goals");
      }
      // One timeline: a step must last as long, and the modules be as large, in every panel.
      if (e.dt != reference.dt || e.radius != reference.radius) {
        throw Error("episodes cannot play side by side on one timeline: " + run.source + which +
                    " has dt = " + std::to_string(e.dt) + " and radius " + std::to_string(e.radius) + ", " +
                    first.source + " dt = " + std::to_string(reference.dt) + " and radius " +
                    std::to_string(reference.radius));
      }
      for (std::size_t f = 1; f < e.frames.size(); ++f) {
        if (e.frames[f].step <= e.frames[f - 1].step) {
          throw Error(run.source + ": frame " + std::to_string(f) + " is at step " + std::to_string(e.frames[f].step) +
                      ", not after step " + std::to_string(e.frames[f - 1].step));
        }
      }
    }
  }
}

std::string viewer_html(const std::vector<ViewerRun>& runs, const std::string& title) {
  nlohmann::json data = {{"title", title}, {"palette", palette()}, {"at_goal_distance", kAtGoalDistance}};
  nlohmann::json& columns = data["runs"] = nlohmann::json::array();
  for (const ViewerRun& run : runs) {
    nlohmann::json episodes = nlohmann::json::array();
    for (const EpisodeRecord& e : run.episodes) {
      nlohmann::json episode = episode_to_json(e);
      // A script's numbers are doubles: a 64-bit seed keeps its digits only as text.
      episode["seed"] = std::to_string(e.seed);
      episodes.push_back(std::move(episode));
    }
    columns.push_back({{"label", run.label}, {"episodes", std::move(episodes)}});
  }
  const ViewerPage page = viewer_page();
  std::string html(page.before_data);
  // Invalid UTF-8 in a name becomes U+FFFD rather than failing the whole page.
  html += script_safe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  html += page.after_data;
  return html;
}

void write_viewer(const std::vector<ViewerRun>& runs, const std::string& title, const std::string& path) {
  check_viewer_runs(runs);
  write_file_atomic(path, viewer_html(runs, title));
}

}  // namespace ffr
