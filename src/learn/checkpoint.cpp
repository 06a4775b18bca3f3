#include "learn/checkpoint.hpp"

#include <chrono>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "core/isolated_run.hpp"
#include "core/settings_json.hpp"
#include "core/types.hpp"
#include "env/observation.hpp"
#include "learn/learn_settings.hpp"
#include "learn/method.hpp"

namespace ffr {
namespace {

constexpr const char* kFormat = "ffr-checkpoint-1";
// Opening a checkpoint takes milliseconds; a child still busy after this has hung.
constexpr std::chrono::seconds kOpenTimeLimit{120};

/// The networks and optimiser states are the file's contents, a few times over while
/// libtorch unpacks them.
constexpr std::uint64_t kLoadExpansion = 8;

/// Opens the archive and returns its metadata; throws Error unless it is an ffr checkpoint.
nlohmann::json open_archive(const std::string& path, torch::serialize::InputArchive& archive) {
  try {
    archive.load_from(path);
    c10::IValue value;
    if (!archive.try_read("meta", value) || !value.isString()) throw Error("");
    nlohmann::json meta = nlohmann::json::parse(value.toStringRef());
    if (!meta.is_object() || meta.value("format", "") != kFormat) throw Error("");
    return meta;
  } catch (const std::exception&) {
    throw Error("'" + path + "' is not a readable ffr checkpoint (truncated, corrupt or another format)");
  }
}

/// meta[key] as a T, exactly (no narrowing); throws Error(malformed + ...) otherwise.
template <class T>
T field(const nlohmann::json& meta, const char* key, const std::string& malformed) {
  const std::string problem = malformed + "'" + key + "' is missing, has the wrong type or does not fit it";
  if (!meta.contains(key) || !converts_exactly<T>(meta[key])) throw Error(problem);
  try {
    return meta[key].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(problem);
  }
}

/// The metadata as a CheckpointInfo, each field checked (see read_checkpoint).
CheckpointInfo parse_info(const std::string& path, const nlohmann::json& meta) {
  const std::string malformed = "'" + path + "' is an ffr checkpoint with malformed metadata: ";
  CheckpointInfo info;
  info.seed = field<std::uint64_t>(meta, "seed", malformed);
  info.iteration = field<int>(meta, "iteration", malformed);
  info.agent_steps = field<std::int64_t>(meta, "agent_steps", malformed);
  info.elapsed = field<double>(meta, "elapsed", malformed);
  info.observation_size = field<int>(meta, "observation_size", malformed);
  info.settings = with_settings_added_since(field<nlohmann::json>(meta, "settings", malformed));
  // A checkpoint holds every setting, so one without learn.base predates residual control:
  // its policy acts alone, whatever today's default.
  if (info.settings.is_object() && info.settings.contains("learn") && info.settings["learn"].is_object() &&
      !info.settings["learn"].contains("base")) {
    info.settings["learn"]["base"] = "none";
  }
  info.rng_state = field<std::string>(meta, "rng_state", malformed);
  if (meta.contains("other_rng_states")) {
    info.other_rng_states = field<std::vector<std::string>>(meta, "other_rng_states", malformed);
  }
  info.history = field<std::vector<nlohmann::json>>(meta, "history", malformed);
  // The networks are built from these before any tensor is read, so they are checked first:
  // a corrupt size would otherwise allocate without bound.
  RunSettings settings;
  try {
    settings = run_settings_from_json(info.settings);
    validate(settings.env);
    validate(settings.learn);
  } catch (const Error& e) {
    throw Error(malformed + "its settings: " + e.what());
  }
  // Checkpoints written before the module count was stored ran a named task of
  // task.modules modules.
  info.modules = meta.contains("modules") ? field<int>(meta, "modules", malformed) : settings.env.task.modules;
  if (info.iteration < 0 || info.agent_steps < 0 || !(info.elapsed >= 0)) {
    throw Error(malformed + "negative progress counts");
  }
  if (info.modules < 1 || info.modules > kMaxModules) {
    throw Error(malformed + "module count " + std::to_string(info.modules) + " outside [1, " +
                std::to_string(kMaxModules) + "]");
  }
  if (info.observation_size != observation_size(settings.env.observation)) {
    throw Error(malformed + "observation size " + std::to_string(info.observation_size) + " where its settings give " +
                std::to_string(observation_size(settings.env.observation)));
  }
  return info;
}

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
                               {"other_rng_states", info.other_rng_states},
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
  // libtorch crashes on some malformed archives, in its unpickler and in Adam::load (found
  // by fuzzing, docs/reliability.md), so the whole load is first done in a child process,
  // which turns a crash into an Error. One thread there: OpenMP does not survive a fork in
  // a process that already used it.
  run_isolated(
      [&] {
        torch::set_num_threads(1);
        torch::serialize::InputArchive probe;
        const CheckpointInfo info = parse_info(path, open_archive(path, probe));
        load_checkpoint_learner(path, info, run_settings_from_json(info.settings), probe);
      },
      "'" + path + "' is not a readable ffr checkpoint", kOpenTimeLimit, read_budget(path, kLoadExpansion));
  return parse_info(path, open_archive(path, archive));
}

void load_learner(const std::string& path, torch::serialize::InputArchive& archive, PpoLearner& learner) {
  try {
    learner.load(archive);
  } catch (const c10::Error&) {
    throw Error("checkpoint '" + path + "' does not fit these settings (network shapes differ) or is corrupt");
  }
}

CheckpointLearner load_checkpoint_learner(const std::string& path, const CheckpointInfo& info,
                                          const RunSettings& settings, torch::serialize::InputArchive& archive) {
  CheckpointLearner loaded;
  loaded.method = make_method(settings.learn, info.modules);
  loaded.learner = std::make_unique<PpoLearner>(settings.learn, *loaded.method, info.observation_size,
                                                loaded.method->critic_input_size(info.observation_size));
  load_learner(path, archive, *loaded.learner);
  return loaded;
}

InitializedParts init_from_checkpoint(const std::string& path, const RunSettings& settings, Method& method,
                                      int modules, int observation_size, PpoLearner& learner) {
  torch::serialize::InputArchive archive;
  const CheckpointInfo info = read_checkpoint(path, archive);
  const RunSettings source = run_settings_from_json(info.settings);
  const LearnSettings &from = source.learn, &to = settings.learn;
  if (info.observation_size != observation_size) {
    throw Error("learn.init_from '" + path + "' observes " + std::to_string(info.observation_size) +
                " values per module but this run observes " + std::to_string(observation_size) +
                " (observation.neighbours must match)");
  }
  if (from.hidden != to.hidden || from.layers != to.layers) {
    throw Error("learn.init_from '" + path + "' has " + std::to_string(from.layers) + " hidden layers of " +
                std::to_string(from.hidden) + " units but this run has " + std::to_string(to.layers) + " of " +
                std::to_string(to.hidden) + " (learn.layers and learn.hidden must match)");
  }
  if (from.base != to.base) {
    throw Error("learn.init_from '" + path + "' was trained with learn.base = " + name_of(from.base) +
                " but this run has " + name_of(to.base) +
                ": a correction and an action are not interchangeable");
  }
  const CheckpointLearner loaded = load_checkpoint_learner(path, info, source, archive);
  torch::NoGradGuard no_grad;
  const auto copy = [](const std::vector<torch::Tensor>& values, std::vector<torch::Tensor> into) {
    for (std::size_t k = 0; k < values.size(); ++k) into[k].copy_(values[k]);
  };
  copy(loaded.learner->actor()->parameters(), learner.actor()->parameters());
  InitializedParts parts;
  parts.critics = loaded.method->critics().size() == method.critics().size() &&
                  loaded.method->critic_input_size(observation_size) == method.critic_input_size(observation_size);
  if (parts.critics) {
    for (std::size_t k = 0; k < learner.critics().size(); ++k) {
      copy(loaded.learner->critics()[k]->parameters(), learner.critics()[k]->parameters());
      learner.normalizers()[k].load_state(loaded.learner->normalizers()[k].state());
    }
  }
  auto target = method.coordination_parameters();
  parts.coordination = parts.critics && from.algo == to.algo && info.modules == modules && !target.empty();
  if (parts.coordination) copy(loaded.method->coordination_parameters(), target);
  return parts;
}

}  // namespace ffr
