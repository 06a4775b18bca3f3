#include "learn/policy_export.hpp"

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "env/env.hpp"
#include "env/observation.hpp"
#include "learn/networks.hpp"
#include "learn/policy.hpp"

namespace ffr {
namespace {

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor flat = t.detach().to(torch::kFloat).contiguous().view({-1});
  return {flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel()};
}

}  // namespace

deploy::PolicyData export_policy(PolicyController& policy, std::uint64_t seed) {
  const LearnSettings& l = policy.settings().learn;
  const ObservationSettings& o = policy.settings().env.observation;
  if (o.latch_strain) {
    throw Error("this policy observes its latches' strain (observation.latch_strain), which the exported format "
                "(deploy/policy_file.hpp) has no place for yet");
  }
  deploy::PolicyData data;
  data.observation_size = static_cast<std::uint32_t>(observation_size(o));
  data.own_size = obs::kOwnSize;
  data.neighbour_size = obs::kNeighbourSize;
  data.neighbours = static_cast<std::uint32_t>(o.neighbours);
  data.coordination_index = obs::kCoordination;
  data.action_size = Env::kActionSize;
  data.hidden = static_cast<std::uint32_t>(l.hidden);
  data.layers = static_cast<std::uint32_t>(l.layers);
  if (l.base == BaseController::greedy) {
    data.base = 1;
    data.greedy = greedy_parameters(policy.settings().env.world, base_tuning(l));
  }
  data.coordination = policy.coordination(policy.info().modules, seed);
  // The mean MLP is a Sequential of Linear, Tanh, ..., Linear: Linear k sits at index 2k.
  const auto parameters = policy.actor()->named_parameters();
  for (int k = 0; k <= l.layers; ++k) {
    const std::string layer = "mean.net." + std::to_string(2 * k) + ".";
    data.weights.push_back(values_of(parameters[layer + "weight"]));
    data.biases.push_back(values_of(parameters[layer + "bias"]));
  }
  return data;
}

void write_exported_policy(const std::string& policy_path, const std::string& out, std::uint64_t seed) {
  PolicyController policy(policy_path, true, 0);
  const std::vector<unsigned char> bytes = deploy::serialize(export_policy(policy, seed));
  write_file_atomic(out, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace ffr
