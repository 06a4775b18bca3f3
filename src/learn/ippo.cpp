// IPPO-1 and IPPO-2 (SPEC §8): independent learners; they differ only in the reward.
#include "learn/method_factories.hpp"

namespace ffr {
namespace {

class Ippo final : public Method {
 public:
  explicit Ippo(RewardSignal reward) : reward_(reward) {}
  std::vector<CriticSpec> critics() const override { return {{"V", reward_}}; }

 private:
  RewardSignal reward_;
};

}  // namespace

std::unique_ptr<Method> make_ippo1() { return std::make_unique<Ippo>(RewardSignal::own); }
std::unique_ptr<Method> make_ippo2() { return std::make_unique<Ippo>(RewardSignal::mean_field_or_own); }

}  // namespace ffr
