#include "analysis/warm_start.hpp"

#include "env/env.hpp"
#include "core/error.hpp"

namespace ffr {

Demonstrations demonstrations_of(const Dataset& dataset) {
  const int obs = dataset.manifest.obs_size;
  std::vector<float> observations, actions;
  for (const DemoEpisode& e : dataset.episodes) {
    for (int t = 0; t < e.steps; ++t) {
      for (int i = 0; i < e.modules; ++i) {
        const bool stopped_before = t > 0 && e.dones[static_cast<std::size_t>((t - 1) * e.modules + i)] != 0;
        if (stopped_before) continue;
        const std::size_t row = static_cast<std::size_t>(t * e.modules + i);
        observations.insert(observations.end(), e.obs.begin() + static_cast<std::ptrdiff_t>(row * obs),
                            e.obs.begin() + static_cast<std::ptrdiff_t>((row + 1) * obs));
        actions.insert(actions.end(), e.actions.begin() + static_cast<std::ptrdiff_t>(row * Env::kActionSize),
                       e.actions.begin() + static_cast<std::ptrdiff_t>((row + 1) * Env::kActionSize));
      }
    }
  }
  const long n = static_cast<long>(actions.size()) / Env::kActionSize;
  return {torch::tensor(observations).reshape({n, obs}), torch::tensor(actions).reshape({n, Env::kActionSize})};
}

Demonstrations read_demonstrations(const std::string& path) {
  const Dataset dataset = read_dataset(path);
  if (dataset.episodes.empty()) throw Error(path + ": the dataset holds no episode to learn from");
  return demonstrations_of(dataset);
}

CloningStats warm_start_from_file(Trainer& trainer, const std::string& path) {
  Demonstrations demos = read_demonstrations(path);
  try {
    return trainer.warm_start(std::move(demos));
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace ffr
