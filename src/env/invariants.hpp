#pragma once
// The physical invariants of SPEC §1 that every state of an Env holds, checked after every
// step by tests/test_physics.cpp and by the long runs of bench/physics_invariants.cpp
// (docs/reliability.md), with the random driver both use.
#include <cstdint>
#include <span>
#include <string>

#include "env/controller.hpp"
#include "env/rng.hpp"

namespace ffr {

/// How far a state may stray from the ideal before it counts as a violation.
struct InvariantTolerances {
  /// Interpenetration: centre distance >= 2r - overlap. Box2D resolves contacts softly
  /// (linear slop 0.005, Baumgarte 0.2, 3 position iterations), so crowds pushed by several
  /// motors at once compress their contacts a little. Measured over 10^6 random steps at
  /// N = 12 and 20: deepest overlap 0.051, the per-step worst falling about tenfold per
  /// extra 0.01; over the 8 x 10^6 steps at N = 12 and 64 of docs/reliability.md: 0.054. 0.07 survives a change of trajectories (another compiler, the sanitizer
  /// build) and still catches real failures: before the broad-phase fix in World::release,
  /// modules that had just let go of each other passed through one another by up to 0.25.
  double overlap = 0.07;
  /// Speeds are clamped in single precision after every substep.
  double speed = 1e-5;
};

/// The worst values seen over the states checked, and the first violation.
struct InvariantRecord {
  double min_distance = 1e9;  ///< centre distance, over all pairs
  double max_latch = 0;       ///< centre distance of latched pairs
  double max_speed = 0;
  long states = 0;            ///< states that held every invariant
  long latched = 0;           ///< module-states spent latched
  long episodes = 0;          ///< finished episodes whose metrics were in range
  std::string violation;      ///< "" while every state held; else what broke first, and where
};

/// Checks the state of `env`: finite positions and velocities, speeds within v_max, one
/// valid parent each and never latched both ways, latched pairs within 2r + c_tol, no
/// overlap beyond the tolerance, and a link graph equal to the parent pointers. Returns
/// false, with record.violation saying what broke, on the first violation.
bool check_state(const Env& env, InvariantRecord& record, const InvariantTolerances& tolerances = {});

/// Checks a finished episode's metrics: MC, its geometric and topological halves and CR
/// within [0, 100], AT within [0, T_max dt], completions and steps within their counts.
bool check_metrics(const Env& env, InvariantRecord& record);

/// Random actions for the invariant runs, from the driver's own stream so that a run
/// depends only on its seed. Motions are uniform on [-1, 1]; link actions are uniform
/// (latch, hold and release about equally often, so the topology churns) or sticky (latch
/// 10 %, release 2 %), which grows large latched structures that modules drag and squeeze.
class RandomLinkDriver final : public Controller {
 public:
  enum class Links { uniform, sticky };
  RandomLinkDriver(Links links, std::uint64_t seed) : links_(links), rng_(mix_seed(seed)) {}
  void act(const Env& env, std::span<float> actions) override;

 private:
  Links links_;
  Rng rng_;
};

/// Plays `steps` control steps of `controller` on `env` (episode e reset with
/// episode_seed(seed, 0, e)), checking every state and every finished episode's metrics;
/// stops at the first violation, which record.violation then names with the step.
/// Returns whether none occurred.
bool play_checked(Env& env, Controller& controller, long steps, std::uint64_t seed, InvariantRecord& record,
                  const std::string& name, const InvariantTolerances& tolerances = {});

}  // namespace ffr
