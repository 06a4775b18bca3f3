#pragma once
// Settings for tests that script every action of a small hand-built task: no start
// jitter, and episodes that run until the test stops stepping (no termination criterion).
#include "env/settings.hpp"

namespace ffr::test {

inline EnvSettings scripted_settings(int modules) {
  EnvSettings s;
  s.task.jitter = 0;
  s.task.modules = modules;
  s.episode.termination = TerminationMode::fixed;
  s.episode.fixed_steps = 1000;
  s.episode.t_max = 1000;
  s.reward.c_c = 0;  // rewards as equation (1) gives them; a test of a cost sets its own
  s.reward.c_b = 0;
  s.reward.c_a = 0;
  return s;
}

}  // namespace ffr::test
