#pragma once
// A training run small enough for a test: r2t with 6 modules, 40-step episodes, 2 worlds
// on one thread, 16 hidden units, minibatches of 128 and 2 epochs; learning from scratch
// (learn.base = none), so the PPO machinery alone is what a test sees.
#include <string>

#include "learn/learn_settings.hpp"

namespace ffr::test {

inline RunSettings tiny_training(const std::string& algo) {
  RunSettings s;
  s.env.task.name = "r2t";
  s.env.task.modules = 6;
  s.env.episode.t_max = 40;
  s.learn.algo = parse_name<Algorithm>("algo", algo);
  s.learn.base = BaseController::none;
  s.learn.worlds = 2;
  s.learn.env_threads = 1;
  s.learn.hidden = 16;
  s.learn.minibatch = 128;
  s.learn.epochs = 2;
  return s;
}

}  // namespace ffr::test
