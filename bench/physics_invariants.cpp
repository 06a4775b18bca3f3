// The long physics invariant runs of docs/reliability.md: random actions, link actions
// included, on every built-in shape at N = 12 and N = 64, every state checked (check_state)
// and every finished episode's metrics (check_metrics). Not a test: 10^6 steps per run take
// minutes at N = 64.
//
//   build/bench/physics_invariants [STEPS]        (default 1000000 per shape and size)
//
// Prints one line per run with the worst values seen; exits 1 on the first violation.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "env/env.hpp"
#include "env/invariants.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"

int main(int argc, char** argv) {
  using namespace ffr;
  const long steps = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 1'000'000;
  if (steps <= 0) {
    std::fprintf(stderr, "usage: physics_invariants [STEPS > 0]\n");
    return 2;
  }
  EnvSettings settings;
  settings.episode.termination = TerminationMode::fixed;
  settings.episode.fixed_steps = 500;  // restart from the dense start shape every 500 steps
  settings.episode.t_max = 500;
  std::printf("%-10s %3s %8s %10s %9s %11s %10s %9s %8s %7s\n", "shape", "N", "links", "steps", "min dist",
              "max latched", "max speed", "latched", "episodes", "s");
  std::uint64_t seed = 0;
  for (const int n : {12, 64}) {
    for (const std::string_view shape : builtin_shape_names()) {
      const std::string start(shape);
      const std::string target = start == "triangle" ? "rectangle" : "triangle";
      auto task = std::make_shared<Task>(
          make_task(start + "->" + target, make_builtin_shape(start, n), make_builtin_shape(target, n), true));
      Env env(task, settings);
      // Half the steps each with churning and with sticky link actions.
      for (const auto links : {RandomLinkDriver::Links::uniform, RandomLinkDriver::Links::sticky}) {
        RandomLinkDriver driver(links, ++seed);
        InvariantRecord record;
        const auto begin = std::chrono::steady_clock::now();
        const bool held = play_checked(env, driver, steps / 2, seed, record, start + " N=" + std::to_string(n));
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        std::printf("%-10s %3d %8s %10ld %9.4f %11.4f %10.7f %9.2f %8ld %7.0f\n", start.c_str(), n,
                    links == RandomLinkDriver::Links::uniform ? "uniform" : "sticky", record.states - 1,
                    record.min_distance, record.max_latch, record.max_speed,
                    static_cast<double>(record.latched) / static_cast<double>(record.states * n), record.episodes,
                    seconds);
        std::fflush(stdout);
        if (!held) {
          std::fprintf(stderr, "violation: %s\n", record.violation.c_str());
          return 1;
        }
      }
    }
  }
  return 0;
}
