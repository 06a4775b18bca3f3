#include "learn/checkpoint.hpp"

#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/file_io.hpp"

namespace ffr {
namespace {

constexpr const char* kFormat = "ffr-checkpoint-1";

}  // namespace

void write_checkpoint(const std::string& path, const CheckpointInfo& info, const PpoLearner& learner) {
  torch::serialize::OutputArchive archive;
  const nlohmann::json meta = {{"format", kFormat},
                               {"seed", info.seed},
                               {"iteration", info.iteration},
                               {"agent_steps", info.agent_steps},
                               {"elapsed", info.elapsed},
                               {"observation_size", info.observation_size},
                               {"modules", info.modules},
                               {"settings", info.settings},
                               {"rng_state", info.rng_state},
                               {"history", info.history}};
  archive.write("meta", c10::IValue(meta.dump()));
  learner.save(archive);
  // Serialised in memory, then written by write_file_atomic: libtorch's own file writer
  // aborts the process (from a destructor) when a write fails, e.g. on a full disk.
  std::ostringstream bytes;
  try {
    archive.save_to(bytes);
  } catch (const c10::Error& e) {
    throw Error("cannot serialise checkpoint '" + path + "': " + e.what_without_backtrace());
  }
  write_file_atomic(path, bytes.str());
}

CheckpointInfo read_checkpoint(const std::string& path, torch::serialize::InputArchive& archive) {
  if (!std::filesystem::exists(path)) throw Error("no checkpoint at '" + path + "'");
  nlohmann::json meta;
  try {
    archive.load_from(path);
    c10::IValue value;
    if (!archive.try_read("meta", value) || !value.isString()) throw Error("");
    meta = nlohmann::json::parse(value.toStringRef());
    if (meta.value("format", "") != kFormat) throw Error("");
  } catch (const std::exception&) {
    throw Error("'" + path + "' is not a readable ffr checkpoint (truncated, corrupt or another format)");
  }
  CheckpointInfo info;
  info.seed = meta["seed"].get<std::uint64_t>();
  info.iteration = meta["iteration"].get<int>();
  info.agent_steps = meta["agent_steps"].get<std::int64_t>();
  info.elapsed = meta["elapsed"].get<double>();
  info.observation_size = meta["observation_size"].get<int>();
  info.settings = meta["settings"];
  // Checkpoints before the module count was stored: their task was a named one of
  // task.modules modules.
  info.modules = meta.contains("modules") ? meta["modules"].get<int>()
                                          : info.settings["task"]["modules"].get<int>();
  info.rng_state = meta["rng_state"].get<std::string>();
  info.history = meta["history"].get<std::vector<nlohmann::json>>();
  return info;
}

void load_learner(const std::string& path, torch::serialize::InputArchive& archive, PpoLearner& learner) {
  try {
    learner.load(archive);
  } catch (const c10::Error&) {
    throw Error("checkpoint '" + path + "' does not fit these settings (network shapes differ) or is corrupt");
  }
}

}  // namespace ffr
