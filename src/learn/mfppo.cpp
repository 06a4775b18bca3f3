// MFPPO (SPEC §8): own reward, a critic that also sees the neighbourhood's mean
// observation and mean action; the actor is unchanged.
#include "learn/methods.hpp"

namespace ffr {
namespace {

class Mfppo final : public Method {
 public:
  std::vector<CriticSpec> critics() const override { return {{"V", RewardSignal::own}}; }
  bool mean_field_critic_input() const override { return true; }
};

}  // namespace

std::unique_ptr<Method> make_mfppo() { return std::make_unique<Mfppo>(); }

}  // namespace ffr
