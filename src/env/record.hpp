#pragma once
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "env/conflicts.hpp"
#include "env/configuration.hpp"
#include "env/metrics.hpp"

namespace ffr {

/// The state of an episode after one control step (step 0: after reset).
struct RecordedFrame {
  int step = 0;
  std::vector<Vec2> positions;
  std::vector<int> parents;
  ModuleMask terminated = 0;
  /// What the viewer's inspector shows. Each is empty in a record written before it was
  /// kept, or one entry per module: the true velocity, R_i (1) of the step that led to this
  /// frame (0 at step 0), and the coordination input the module observed (α, φ, ...).
  std::vector<Vec2> velocities{};
  std::vector<float> rewards{};
  std::vector<float> coordination{};
};

/// Everything needed to replay, score or draw an episode: the task's goals and target
/// topology, each frame, and the conflict log.
struct EpisodeRecord {
  std::string task;
  std::string controller{};  ///< who played it ("greedy", a policy's run folder), "" if not said
  std::uint64_t seed = 0;
  double radius = 0.5;
  double dt = 0.1;
  std::vector<Vec2> goals;
  std::vector<int> target_parents;
  std::vector<RecordedFrame> frames;
  std::vector<ConflictEvent> events;
  EpisodeMetrics metrics;

  int size() const { return static_cast<int>(goals.size()); }
};

nlohmann::json episode_to_json(const EpisodeRecord& record);
/// Throws Error naming `source` when the document is not an episode record.
EpisodeRecord episode_from_json(const nlohmann::json& j, const std::string& source);
void to_json(nlohmann::json& j, const EpisodeMetrics& m);

}  // namespace ffr
