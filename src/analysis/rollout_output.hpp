#pragma once
// A rollout's results on disk: its folder of settings, metrics and episode records, and
// its rendered episodes. The rollout itself is env's (env/rollout.hpp).
#include <nlohmann/json.hpp>
#include <string>

#include "env/rollout.hpp"

namespace ffr {

/// Writes a rollout's folder atomically file by file: settings.json (the command, the
/// resolved `settings`, the versions and the time, beside the command's own `details`:
/// its seed, controller, ...), metrics.csv (one row per episode), summary.json and
/// episodes/episode_NNN.json.
void write_rollout(const std::string& dir, const RolloutResult& result, const std::string& command,
                   const EnvSettings& settings, nlohmann::json details);

/// Draws every recorded episode as `dir`/episode_E.png (film strip) and .gif, and writes
/// `dir`/view.html: the interactive viewer of them (render/viewer.hpp), with the episodes
/// of `beside`, played on the same seeds, in step beside them. Each column is labelled with
/// its records' controller.
void render_rollout(const std::string& dir, const RolloutResult& result, const RolloutResult* beside = nullptr);

}  // namespace ffr
