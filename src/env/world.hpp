#pragma once
#include <memory>
#include <span>
#include <vector>

#include "env/conflicts.hpp"
#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "env/settings.hpp"

class b2World;
class b2Body;
class b2Joint;

namespace ffr {

/// The physical world of SPEC §1 on Box2D 2.4: disk modules with capped motors and speed,
/// and the freeform latch as a centre-to-centre distance joint. It knows nothing of tasks
/// or rewards; it reports contacts that begin with a high closing speed.
class World {
 public:
  World(const WorldSettings& settings, const Configuration& start);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int size() const { return static_cast<int>(bodies_.size()); }
  const WorldSettings& settings() const { return settings_; }

  /// Sets module i's motor command (clipped to [-1, 1]^2); it acts until changed.
  void set_motor(int i, double sx, double sy);
  /// Latches i to j (i must be free) and releases i's latch.
  void latch(int i, int j);
  void release(int i);

  /// Advances one control step (substeps with the speed cap after each). Contacts that
  /// begin between unlinked modules faster than `collision_speed` are appended to
  /// `collisions` with `step` set.
  void step(int step, double collision_speed, std::vector<ConflictEvent>& collisions);

  Vec2 position(int i) const;
  Vec2 velocity(int i) const;
  int parent(int i) const { return parents_[i]; }
  std::span<const int> parents() const { return parents_; }
  const LinkGraph& links() const { return links_; }
  /// Centre distance <= 2r + c_tol.
  bool touching(int i, int j) const;
  /// The largest force i's latch joint exerted in any substep of the last control step (0
  /// when free): an impact loads a joint for one substep only.
  double latch_force(int i) const { return latches_[i] == nullptr ? 0.0 : peak_latch_force_[i]; }

  /// The raw Box2D world, for benchmarks that compare against it.
  b2World& box2d() { return *world_; }

 private:
  class ContactListener;
  WorldSettings settings_;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<ContactListener> listener_;
  std::vector<b2Body*> bodies_;
  std::vector<b2Joint*> latches_;  ///< child's joint, nullptr when free
  std::vector<int> parents_;
  std::vector<float> motor_x_, motor_y_;
  std::vector<double> peak_latch_force_;
  LinkGraph links_;
};

}  // namespace ffr
