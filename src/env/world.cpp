#include "env/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ffr {
namespace {

/// Contacts closing slower than this fraction of v_max do not bounce: modules that push
/// each other slowly stay in resting contact instead of chattering.
constexpr double kRestitutionSpeed = 0.1;

int module_of(b2Fixture* fixture) {
  return static_cast<int>(fixture->GetBody()->GetUserData().pointer) - 1;
}

}  // namespace

/// Collects contacts that begin with a closing speed above the threshold (SPEC §5).
/// Linked pairs never touch in Box2D's eyes (their joint disables the contact), so every
/// contact reported here is between modules that are not linked.
class World::ContactListener final : public b2ContactListener {
 public:
  void arm(int step, double threshold, std::vector<ConflictEvent>* out) {
    step_ = step;
    threshold_ = threshold;
    out_ = out;
  }

  void BeginContact(b2Contact* contact) override {
    b2Body* a = contact->GetFixtureA()->GetBody();
    b2Body* b = contact->GetFixtureB()->GetBody();
    const b2Vec2 pa = a->GetPosition(), pb = b->GetPosition();
    const b2Vec2 va = a->GetLinearVelocity(), vb = b->GetLinearVelocity();
    const CollisionJudgement j = judge_collision(module_of(contact->GetFixtureA()), module_of(contact->GetFixtureB()),
                                                 pa.x, pa.y, pb.x, pb.y, va.x, va.y, vb.x, vb.y);
    if (j.closing_speed > threshold_ && out_ != nullptr) {
      out_->push_back({step_, ConflictKind::collision, j.cause, j.other});
    }
  }

 private:
  int step_ = 0;
  double threshold_ = 0;
  std::vector<ConflictEvent>* out_ = nullptr;
};

World::World(const WorldSettings& settings, const Configuration& start)
    : settings_(settings),
      world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))),
      listener_(std::make_unique<ContactListener>()),
      links_(start.size()) {
  const int n = start.size();
  world_->SetContactListener(listener_.get());
  world_->SetAllowSleeping(false);
  b2CircleShape disk;
  disk.m_radius = static_cast<float>(settings.radius);
  b2FixtureDef fixture;
  fixture.shape = &disk;
  fixture.density = static_cast<float>(settings.mass / (std::numbers::pi * settings.radius * settings.radius));
  fixture.friction = static_cast<float>(settings.module_friction);
  fixture.restitution = static_cast<float>(settings.restitution);
  fixture.restitutionThreshold = static_cast<float>(kRestitutionSpeed * settings.v_max);
  bodies_.reserve(n);
  for (int i = 0; i < n; ++i) {
    b2BodyDef body;
    body.type = b2_dynamicBody;
    body.fixedRotation = true;
    body.linearDamping = static_cast<float>(settings.linear_damping);
    body.position.Set(static_cast<float>(start.positions[i].x()), static_cast<float>(start.positions[i].y()));
    body.userData.pointer = static_cast<std::uintptr_t>(i + 1);
    bodies_.push_back(world_->CreateBody(&body));
    bodies_.back()->CreateFixture(&fixture);
  }
  latches_.assign(n, nullptr);
  parents_.assign(n, kNoParent);
  motor_x_.assign(n, 0.0f);
  motor_y_.assign(n, 0.0f);
  peak_latch_force_.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (start.parents[i] >= 0) latch(i, start.parents[i]);
  }
}

World::~World() = default;

void World::set_motor(int i, double sx, double sy) {
  const double f = settings_.f_max;
  motor_x_[i] = static_cast<float>(f * std::clamp(sx, -1.0, 1.0));
  motor_y_[i] = static_cast<float>(f * std::clamp(sy, -1.0, 1.0));
}

void World::latch(int i, int j) {
  release(i);
  const float contact = static_cast<float>(2.0 * settings_.radius);
  b2DistanceJointDef def;
  def.bodyA = bodies_[i];
  def.bodyB = bodies_[j];
  def.collideConnected = false;
  def.minLength = contact;
  def.maxLength = contact + static_cast<float>(settings_.c_tol / 2.0);
  def.length = std::clamp((bodies_[i]->GetPosition() - bodies_[j]->GetPosition()).Length(), def.minLength,
                          def.maxLength);
  latches_[i] = world_->CreateJoint(&def);
  parents_[i] = j;
  links_.link(i, j);
}

void World::release(int i) {
  if (latches_[i] == nullptr) return;
  world_->DestroyJoint(latches_[i]);
  // DestroyJoint only re-filters contacts that already exist, and the joint removed the
  // one between i and its parent; without touching i's broad-phase proxy the pair is not
  // looked up again until a fat AABB is left, so the two could pass through each other.
  bodies_[i]->GetFixtureList()->Refilter();
  latches_[i] = nullptr;
  links_.unlink(i, parents_[i]);
  parents_[i] = kNoParent;
}

void World::step(int step, double collision_speed, std::vector<ConflictEvent>& collisions) {
  listener_->arm(step, collision_speed, &collisions);
  const float h = static_cast<float>(settings_.dt / settings_.substeps);
  const float v_max = static_cast<float>(settings_.v_max);
  std::fill(peak_latch_force_.begin(), peak_latch_force_.end(), 0.0);
  for (int k = 0; k < settings_.substeps; ++k) {
    for (int i = 0; i < size(); ++i) bodies_[i]->ApplyForceToCenter(b2Vec2(motor_x_[i], motor_y_[i]), false);
    world_->Step(h, settings_.velocity_iterations, settings_.position_iterations);
    for (b2Body* body : bodies_) {
      const b2Vec2 v = body->GetLinearVelocity();
      const float speed = v.Length();
      if (speed > v_max) body->SetLinearVelocity((v_max / speed) * v);
    }
    for (int i = 0; i < size(); ++i) {
      if (latches_[i] == nullptr) continue;
      peak_latch_force_[i] = std::max(peak_latch_force_[i], static_cast<double>(latches_[i]->GetReactionForce(1.0f / h).Length()));
    }
  }
  listener_->arm(step, collision_speed, nullptr);
}

Vec2 World::position(int i) const {
  const b2Vec2 p = bodies_[i]->GetPosition();
  return {p.x, p.y};
}

Vec2 World::velocity(int i) const {
  const b2Vec2 v = bodies_[i]->GetLinearVelocity();
  return {v.x, v.y};
}

bool World::touching(int i, int j) const {
  return (position(i) - position(j)).norm() <= 2.0 * settings_.radius + settings_.c_tol;
}


}  // namespace ffr
