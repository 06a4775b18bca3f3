#include "analysis/dataset.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "analysis/hdf5_file.hpp"
#include "core/error.hpp"
#include "core/isolated_run.hpp"
#include "env/env.hpp"
#include "env/observation.hpp"
#include "core/progress.hpp"
#include "env/rng.hpp"
#include "core/run_info.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;
using hdf5::Failure;
using hdf5::Id;

constexpr char kFormat[] = "ffr-demonstrations";
constexpr int kFormatVersion = 1;
/// How long the isolated first read may take: 2 s of CPU time, plus 1 s per MB of file.
/// Fuzzing found malformed 39 KB files on which libhdf5 1.10 spins (in its global heap,
/// reading a string attribute) until it is stopped; a real read of such a file takes
/// 0.3 s under AddressSanitizer. The wall-clock limit, 60 s plus 1 s per MB, is only for
/// a child that is blocked: on a loaded machine wall time says little about the reader.
struct ReadLimits {
  std::chrono::seconds cpu, wall;
};
ReadLimits read_limits(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = fs::file_size(path, ec);
  const long megabytes = ec ? 0 : static_cast<long>(bytes / 1'000'000);
  return {std::chrono::seconds(2 + megabytes), std::chrono::seconds(60 + megabytes)};
}

/// Plays one episode, keeping every step's observation, the emitted actions and the
/// outcome. The observation is taken after begin_episode, which may set coordination.
DemoEpisode play(Env& env, Controller& controller, std::uint64_t seed, std::vector<float>& actions) {
  const int n = env.size();
  DemoEpisode episode;
  episode.task = env.task().name;
  episode.modules = n;
  episode.obs_size = env.observation_size();
  episode.seed = seed;
  EpisodeHooks hooks;
  hooks.before_step = [&](const Env& e, std::span<const float> chosen) {
    episode.obs.insert(episode.obs.end(), e.observations().begin(), e.observations().end());
    episode.actions.insert(episode.actions.end(), chosen.begin(), chosen.end());
  };
  hooks.after_step = [&](const Env& e) {
    episode.rewards.insert(episode.rewards.end(), e.rewards().begin(), e.rewards().end());
    const ModuleMask stopped = e.done() ? ~ModuleMask{0} : e.terminated_modules();
    for (int i = 0; i < n; ++i) episode.dones.push_back((stopped & module_bit(i)) != 0 ? 1 : 0);
    ++episode.steps;
  };
  run_episode(env, controller, seed, actions, hooks);
  episode.truncated = env.truncated();
  episode.congruence = env.metrics().congruence;
  return episode;
}

void write_episode(hid_t data, int index, const DemoEpisode& e) {
  const std::string name = "demo_" + std::to_string(index);
  const Id group(H5Gcreate2(data, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create group /data/" + name);
  hdf5::write_attribute(group.get(), "task", e.task);
  hdf5::write_attribute(group.get(), "N", e.modules);
  hdf5::write_attribute(group.get(), "seed", e.seed);
  hdf5::write_attribute(group.get(), "steps", e.steps);
  hdf5::write_attribute(group.get(), "truncated", e.truncated ? 1 : 0);
  hdf5::write_attribute(group.get(), "congruence", e.congruence);
  const auto t = static_cast<hsize_t>(e.steps);
  const auto n = static_cast<hsize_t>(e.modules);
  const std::array<hsize_t, 3> obs{t, n, static_cast<hsize_t>(e.obs_size)};
  const std::array<hsize_t, 3> actions{t, n, Env::kActionSize};
  const std::array<hsize_t, 2> per_module{t, n};
  hdf5::write_array(group.get(), "obs", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, obs, e.obs.data());
  hdf5::write_array(group.get(), "actions", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, actions, e.actions.data());
  hdf5::write_array(group.get(), "rewards", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, per_module, e.rewards.data());
  hdf5::write_array(group.get(), "dones", H5T_STD_U8LE, H5T_NATIVE_UINT8, per_module, e.dones.data());
}

/// Closing the file closes every object still open in it, so the final flush happens at
/// the one close whose status is checked.
Id strong_close_access() {
  Id access(H5Pcreate(H5P_FILE_ACCESS), "cannot make a file access property list");
  hdf5::check(H5Pset_fclose_degree(access.get(), H5F_CLOSE_STRONG), "cannot set the file close degree");
  return access;
}

/// The temporary file beside the target; removed unless it was renamed into place.
class Temporary {
 public:
  explicit Temporary(const std::string& target) : path_(target + ".tmp." + std::to_string(::getpid())) {}
  ~Temporary() {
    std::error_code ec;
    if (!committed_) fs::remove(path_, ec);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  const std::string& path() const { return path_; }
  void commit(const std::string& target) {
    std::error_code ec;
    fs::rename(path_, target, ec);
    if (ec) throw Error("cannot write '" + target + "': " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_;
  bool committed_ = false;
};

/// The file-level attributes the recorder owns; `stats` fills in the counts.
nlohmann::json file_attributes(const std::vector<std::shared_ptr<const Task>>& tasks, const EnvSettings& settings,
                               const DatasetOptions& options, const DatasetStats& stats) {
  nlohmann::json names = nlohmann::json::array();
  for (const auto& task : tasks) names.push_back(task->name);
  return {{"format", kFormat},
          {"format_version", kFormatVersion},
          {"planner", options.planner},
          {"settings", nlohmann::json(settings).dump()},
          {"versions", versions_json().dump()},
          {"tasks", names.dump()},
          {"seed", options.seed},
          {"episodes_per_task", options.episodes},
          {"obs_size", observation_size(settings.observation)},
          {"action_size", Env::kActionSize},
          {"kept", stats.kept},
          {"dropped_conflict", stats.dropped_conflict},
          {"created", utc_timestamp()}};
}

void check_options(const std::vector<std::shared_ptr<const Task>>& tasks, const EnvSettings& settings,
                   const DatasetOptions& options) {
  if (tasks.empty()) throw Error("a dataset needs at least one task");
  if (std::find(tasks.begin(), tasks.end(), nullptr) != tasks.end()) throw Error("a dataset task is missing");
  if (options.episodes < 1) {
    throw Error("episodes per task must be >= 1, got " + std::to_string(options.episodes));
  }
  if (options.planner.empty()) throw Error("a dataset needs the name of the planner or controller that made it");
  if (!options.attributes.is_object()) throw Error("extra dataset attributes must be a JSON object");
  const nlohmann::json own = file_attributes(tasks, settings, options, {});
  for (const auto& [name, value] : options.attributes.items()) {
    if (own.contains(name))
      throw Error("dataset attribute '" + name + "' is written by the recorder and cannot be set");
  }
}

const nlohmann::json& required(const nlohmann::json& attributes, const std::string& name, const std::string& where) {
  const auto found = attributes.find(name);
  if (found == attributes.end()) throw Failure(where + " has no attribute '" + name + "'");
  return *found;
}

std::string string_attribute(const nlohmann::json& attributes, const std::string& name, const std::string& where) {
  const nlohmann::json& value = required(attributes, name, where);
  if (!value.is_string()) throw Failure("attribute '" + name + "' of " + where + " must be a string");
  return value.get<std::string>();
}

template <class Integer>
Integer integer_attribute(const nlohmann::json& attributes, const std::string& name, const std::string& where) {
  const nlohmann::json& value = required(attributes, name, where);
  if (!value.is_number_integer()) throw Failure("attribute '" + name + "' of " + where + " must be an integer");
  return value.get<Integer>();
}

int count_attribute(const nlohmann::json& attributes, const std::string& name, const std::string& where) {
  const auto value = integer_attribute<std::int64_t>(attributes, name, where);
  if (value < 0 || value > 1'000'000'000) {
    throw Failure("attribute '" + name + "' of " + where + " is out of range: " + std::to_string(value));
  }
  return static_cast<int>(value);
}

nlohmann::json json_attribute(const nlohmann::json& attributes, const std::string& name, const std::string& where) {
  const std::string text = string_attribute(attributes, name, where);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded()) throw Failure("attribute '" + name + "' of " + where + " is not JSON text");
  return value;
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string text = "[";
  for (std::size_t d = 0; d < dims.size(); ++d) text += (d ? ", " : "") + std::to_string(dims[d]);
  return text + "]";
}

void check_shape(hid_t group, const std::string& where, const std::string& name, const std::vector<hsize_t>& expected) {
  if (!hdf5::has_member(group, name)) throw Failure(where + " has no dataset '" + name + "'");
  const std::vector<hsize_t> shape = hdf5::array_shape(group, name);
  if (shape != expected) {
    throw Failure(where + "/" + name + " has shape " + shape_text(shape) + ", expected " + shape_text(expected));
  }
}

DemoEpisode read_episode(hid_t data, int index, int obs_size) {
  const std::string where = "/data/demo_" + std::to_string(index);
  if (!hdf5::has_member(data, "demo_" + std::to_string(index))) throw Failure("missing group " + where);
  const Id group(H5Gopen2(data, ("demo_" + std::to_string(index)).c_str(), H5P_DEFAULT), "cannot open " + where);
  const nlohmann::json attributes = hdf5::read_attributes(group.get());
  DemoEpisode e;
  e.task = string_attribute(attributes, "task", where);
  e.modules = count_attribute(attributes, "N", where);
  e.obs_size = obs_size;
  e.steps = count_attribute(attributes, "steps", where);
  e.seed = integer_attribute<std::uint64_t>(attributes, "seed", where);
  e.truncated = integer_attribute<std::int64_t>(attributes, "truncated", where) != 0;
  const nlohmann::json& congruence = required(attributes, "congruence", where);
  if (!congruence.is_number()) throw Failure("attribute 'congruence' of " + where + " must be a number");
  e.congruence = congruence.get<double>();

  const auto t = static_cast<hsize_t>(e.steps);
  const auto n = static_cast<hsize_t>(e.modules);
  check_shape(group.get(), where, "obs", {t, n, static_cast<hsize_t>(obs_size)});
  check_shape(group.get(), where, "actions", {t, n, Env::kActionSize});
  check_shape(group.get(), where, "rewards", {t, n});
  check_shape(group.get(), where, "dones", {t, n});
  const std::size_t rows = static_cast<std::size_t>(t * n);
  e.obs.resize(rows * static_cast<std::size_t>(obs_size));
  e.actions.resize(rows * Env::kActionSize);
  e.rewards.resize(rows);
  e.dones.resize(rows);
  hdf5::read_array(group.get(), "obs", H5T_NATIVE_FLOAT, e.obs.data());
  hdf5::read_array(group.get(), "actions", H5T_NATIVE_FLOAT, e.actions.data());
  hdf5::read_array(group.get(), "rewards", H5T_NATIVE_FLOAT, e.rewards.data());
  hdf5::read_array(group.get(), "dones", H5T_NATIVE_UINT8, e.dones.data());
  return e;
}

DatasetManifest read_manifest(const nlohmann::json& attributes) {
  DatasetManifest m;
  m.planner = string_attribute(attributes, "planner", "/");
  m.settings = json_attribute(attributes, "settings", "/");
  m.versions = json_attribute(attributes, "versions", "/");
  const nlohmann::json tasks = json_attribute(attributes, "tasks", "/");
  if (!tasks.is_array()) throw Failure("attribute 'tasks' of / must be a JSON array");
  for (const nlohmann::json& task : tasks) {
    if (!task.is_string()) throw Failure("attribute 'tasks' of / must list task names");
    m.tasks.push_back(task.get<std::string>());
  }
  m.seed = integer_attribute<std::uint64_t>(attributes, "seed", "/");
  m.episodes_per_task = count_attribute(attributes, "episodes_per_task", "/");
  m.obs_size = count_attribute(attributes, "obs_size", "/");
  m.kept = count_attribute(attributes, "kept", "/");
  m.dropped_conflict = count_attribute(attributes, "dropped_conflict", "/");
  if (count_attribute(attributes, "action_size", "/") != Env::kActionSize) {
    throw Failure("attribute 'action_size' of / must be " + std::to_string(Env::kActionSize));
  }
  m.attributes = attributes;
  return m;
}

}  // namespace

DatasetStats record_dataset(const std::string& path, const std::vector<std::shared_ptr<const Task>>& tasks,
                            const EnvSettings& settings, Controller& controller, const DatasetOptions& options,
                            bool show_progress) {
  validate(settings);
  check_options(tasks, settings, options);
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error("cannot write '" + path + "': cannot create its folder: " + ec.message());
  }

  Temporary temporary(path);
  // HDF5's own message for an unwritable folder is a dump of open(2) flags; ask first.
  if (!std::ofstream(temporary.path(), std::ios::binary)) {
    throw Error("cannot write '" + path + "': " + std::strerror(errno));
  }
  const hdf5::QuietErrors quiet;
  DatasetStats stats;
  stats.requested = static_cast<int>(tasks.size()) * options.episodes;
  try {
    const Id access = strong_close_access();
    Id file(H5Fcreate(temporary.path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()), "cannot create the file");
    {
      const Id data(H5Gcreate2(file.get(), "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "cannot create group /data");
      Progress progress("dataset", stats.requested, "episodes");
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        Env env(tasks[k], settings);
        std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
        for (int e = 0; e < options.episodes; ++e) {
          const std::uint64_t seed = episode_seed(options.seed, k, static_cast<std::uint64_t>(e));
          const DemoEpisode episode = play(env, controller, seed, actions);
          if (env.events().empty()) {
            write_episode(data.get(), stats.kept++, episode);
            stats.kept_steps += episode.steps;
          } else {
            ++stats.dropped_conflict;
          }
          if (show_progress) {
            progress.update(stats.kept + stats.dropped_conflict, "kept " + std::to_string(stats.kept) + ", dropped " +
                                                                     std::to_string(stats.dropped_conflict));
          }
        }
      }
      if (show_progress) progress.finish(stats.requested);
      const Id root(H5Gopen2(file.get(), "/", H5P_DEFAULT), "cannot open the root group");
      const nlohmann::json own = file_attributes(tasks, settings, options, stats);
      for (const auto& [name, value] : own.items()) hdf5::write_attribute(root.get(), name, value);
      for (const auto& [name, value] : options.attributes.items()) hdf5::write_attribute(root.get(), name, value);
    }
    file.close("cannot finish the file");
  } catch (const Failure& failure) {
    throw Error("cannot write '" + path + "': " + failure.what());
  }
  temporary.commit(path);
  return stats;
}

namespace {

Dataset read_in_process(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error("cannot read dataset '" + path + "': no such file");
  const hdf5::QuietErrors quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error("cannot read dataset '" + path + "': not an HDF5 file");
  try {
    const Id access = strong_close_access();
    const Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.get()), "cannot open the file");
    const Id root(H5Gopen2(file.get(), "/", H5P_DEFAULT), "cannot open the root group");
    const nlohmann::json attributes = hdf5::read_attributes(root.get());
    const auto format = attributes.find("format");
    if (format == attributes.end() || *format != std::string(kFormat)) {
      throw Error("'" + path + "' is an HDF5 file but not an ffr demonstration dataset (its root has no format = '" +
                  std::string(kFormat) + "' attribute)");
    }
    const auto version = integer_attribute<std::int64_t>(attributes, "format_version", "/");
    if (version != kFormatVersion) {
      throw Error("'" + path + "' is an ffr dataset of format version " + std::to_string(version) +
                  "; this build reads version " + std::to_string(kFormatVersion));
    }
    Dataset dataset;
    dataset.manifest = read_manifest(attributes);
    if (!hdf5::has_member(root.get(), "data")) throw Failure("missing group /data");
    const Id data(H5Gopen2(root.get(), "data", H5P_DEFAULT), "cannot open group /data");
    const hsize_t members = hdf5::member_count(data.get());
    if (members != static_cast<hsize_t>(dataset.manifest.kept)) {
      throw Failure("/data holds " + std::to_string(members) + " episodes but attribute 'kept' says " +
                    std::to_string(dataset.manifest.kept));
    }
    for (int k = 0; k < dataset.manifest.kept; ++k) {
      dataset.episodes.push_back(read_episode(data.get(), k, dataset.manifest.obs_size));
    }
    return dataset;
  } catch (const Failure& failure) {
    throw Error("cannot read dataset '" + path + "': " + failure.what());
  }
}

}  // namespace

Dataset read_dataset(const std::string& path) {
  // libhdf5 crashes on some malformed files (fuzzing found two places, docs/reliability.md),
  // so a first read in a child process turns a crash into an Error; it costs one more read.
  // The arrays are the file's contents, compressed: allow for their expansion.
  const ReadLimits limits = read_limits(path);
  run_isolated([&] { read_in_process(path); }, "cannot read dataset '" + path + "'", limits.wall, read_budget(path, 16),
               limits.cpu);
  return read_in_process(path);
}

}  // namespace ffr
