#include "analysis/rollout_output.hpp"

#include <cstdio>
#include <sstream>

#include "core/file_io.hpp"
#include "core/run_info.hpp"
#include "render/render.hpp"
#include "render/viewer.hpp"

namespace ffr {

void write_rollout(const std::string& dir, const RolloutResult& result, const std::string& command,
                   const EnvSettings& settings, nlohmann::json details) {
  details["command"] = command;
  details["settings"] = settings;
  details["versions"] = versions_json();
  details["created"] = utc_timestamp();
  write_json_atomic(dir + "/settings.json", details);
  std::ostringstream csv;
  csv << "episode,seed,congruence,geometric,topological,average_time,conflict_rate,completed,conflicts,steps,"
         "terminated\n";
  for (std::size_t e = 0; e < result.metrics.size(); ++e) {
    const EpisodeMetrics& m = result.metrics[e];
    csv << e << ',' << result.seeds[e] << ',' << m.congruence << ',' << m.geometric << ',' << m.topological << ','
        << m.average_time << ',' << m.conflict_rate << ',' << m.completed << ',' << m.conflicts << ',' << m.steps
        << ',' << (m.terminated ? 1 : 0) << '\n';
  }
  write_file_atomic(dir + "/metrics.csv", csv.str());
  write_json_atomic(dir + "/summary.json", summary_to_json(result.summary));
  for (std::size_t e = 0; e < result.records.size(); ++e) {
    char name[64];
    std::snprintf(name, sizeof name, "/episodes/episode_%03zu.json", e);
    write_json_atomic(dir + name, episode_to_json(result.records[e]));
  }
}

void render_rollout(const std::string& dir, const RolloutResult& result, const RolloutResult* beside) {
  for (std::size_t e = 0; e < result.records.size(); ++e) {
    const std::string stem = dir + "/episode_" + std::to_string(e);
    render_film_strip(result.records[e], {}, stem + ".png");
    render_gif(result.records[e], stem + ".gif");
  }
  std::vector<ViewerRun> runs;
  for (const RolloutResult* r : {&result, beside}) {
    if (r == nullptr || r->records.empty()) continue;
    runs.push_back({r->records.front().controller, dir, r->records});
  }
  if (!runs.empty()) write_viewer(runs, folder_name(dir), dir + "/view.html");
}

}  // namespace ffr
