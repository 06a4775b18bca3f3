#pragma once
// Demonstration datasets: episodes of any Controller recorded in the simulator, with the
// policy's own observations and the actions the controller emitted, in an HDF5 file that
// h5py reads (layout: docs/datasets.md). Behaviour cloning reads them back as arrays.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "env/controller.hpp"
#include "env/settings.hpp"
#include "env/task.hpp"

namespace ffr {

/// One recorded episode of T steps and N modules, arrays row-major. Row t holds the
/// observation the controller saw before step t, what it emitted, and the outcome.
struct DemoEpisode {
  std::string task;
  int modules = 0;  ///< N
  int obs_size = 0;
  int steps = 0;                    ///< T
  std::uint64_t seed = 0;           ///< Env::reset(seed) on this task replays the episode
  bool truncated = false;           ///< ended at T_max rather than by the termination criterion
  double congruence = 0;            ///< final congruence (SPEC §6), for filtering demonstrations
  std::vector<float> obs;           ///< T x N x obs_size
  std::vector<float> actions;       ///< T x N x 3, as emitted (before the Env's clipping)
  std::vector<float> rewards;       ///< T x N: R_i of equation (1) for step t
  std::vector<std::uint8_t> dones;  ///< T x N: 1 when module i has terminated or the episode ended after step t
};

/// The file-level description of a dataset.
struct DatasetManifest {
  std::string planner;      ///< the controller that produced the demonstrations
  nlohmann::json settings;  ///< the environment settings (to_json(EnvSettings))
  nlohmann::json versions;  ///< versions_json() of the recording build
  std::vector<std::string> tasks;
  std::uint64_t seed = 0;
  int episodes_per_task = 0;
  int obs_size = 0;
  int kept = 0;
  int dropped_conflict = 0;
  nlohmann::json attributes;  ///< every file-level attribute, the caller's extra ones included
};

struct Dataset {
  DatasetManifest manifest;
  std::vector<DemoEpisode> episodes;  ///< in file order: demo_0, demo_1, ...
};

struct DatasetOptions {
  int episodes = 10;  ///< per task
  std::uint64_t seed = 1;
  std::string planner;  ///< written as the "planner" attribute; required
  /// More file-level attributes (command line, planner parameters). Strings and numbers
  /// are stored as such, anything else as its JSON text. Must not reuse a recorder's name.
  nlohmann::json attributes = nlohmann::json::object();
};

struct DatasetStats {
  int requested = 0;  ///< tasks x episodes
  int kept = 0;
  int dropped_conflict = 0;  ///< episodes with at least one conflict event (SPEC §5)
  std::int64_t kept_steps = 0;
};

/// Runs options.episodes episodes of `controller` on every task (episode e of task k uses
/// episode_seed(seed, k, e), so task 0 matches run_rollout with the same seed), keeps
/// the episodes without any conflict, and writes them to `path` atomically. Throws Error
/// naming the path when it cannot be written, and on bad options.
DatasetStats record_dataset(const std::string& path, const std::vector<std::shared_ptr<const Task>>& tasks,
                            const EnvSettings& settings, Controller& controller, const DatasetOptions& options,
                            bool show_progress);

/// Reads a whole dataset. Throws Error naming the file when it is missing, is not HDF5,
/// is not an ffr dataset, or is damaged or inconsistent, also when libhdf5 itself crashes
/// on it (the file is first read in a child process; see run_isolated).
Dataset read_dataset(const std::string& path);

}  // namespace ffr
