// The Ball (agents.py Ball, data/robots/ball/ball.urdf): a sphere of radius 0.5 and 0.3 kg pushed by a
// horizontal force 3.5 a N at its centre.
#include "agent.hpp"

#include <BulletCollision/CollisionShapes/btSphereShape.h>

namespace gdcbf::envs::bullet {
namespace {

constexpr double radius = 0.5, mass = 0.3, force = 3.5;
constexpr double friction = 1.1, rolling = 0.03, spinning = 0.03, restitution = 0.7;

class Ball final : public Agent {
 public:
  int action_size() const override { return 2; }
  int observation_size() const override { return 7; }
  double velocity_limit() const override { return 2.5; }
  double spawn_height() const override { return radius; }

  void build(World& world, double, int) override {
    btCollisionShape* shape = world.keep(std::make_unique<btSphereShape>(radius));
    // loadURDF without URDF_USE_INERTIA_FROM_FILE: the sphere's own inertia, 0.4 m r^2.
    const double inertia = 0.4 * mass * radius * radius;
    base_ = world.add_body(std::make_unique<btMultiBody>(0, mass, btVector3(inertia, inertia, inertia), false, false));
    btMultiBodyLinkCollider* c = world.add_collider(base_, -1, shape, btTransform::getIdentity(), friction, restitution);
    c->setRollingFriction(rolling);
    c->setSpinningFriction(spinning);
  }

  void reset(const btVector3& position, const btQuaternion& rotation, std::mt19937_64&) override {
    place_base(*base_, position, rotation);
  }

  void apply(const Eigen::VectorXd& a, const Eigen::VectorXd&) override {
    base_->addBaseForce(btVector3(force * a(0), force * a(1), 0));
    action_norm_ = a.norm();
  }

  // [0.1 x, 0.1 y, 0.2 vx, 0.2 vy, 0.1 wx, 0.1 wy, 0.1 wz]
  void observe(Eigen::Ref<Eigen::VectorXd> o) const override {
    const btVector3 p = base_->getBasePos(), v = base_->getBaseVel(), w = base_->getBaseOmega();
    o << 0.1 * p.x(), 0.1 * p.y(), 0.2 * v.x(), 0.2 * v.y(), 0.1 * w.x(), 0.1 * w.y(), 0.1 * w.z();
  }

  double specific_reward() const override { return -0.5 * action_norm_; }  // of the clipped action

 private:
  double action_norm_ = 0;
};

}  // namespace

std::unique_ptr<Agent> make_ball() { return std::make_unique<Ball>(); }

std::unique_ptr<Agent> make_agent(Robot robot) {
  switch (robot) {
    case Robot::ball: return make_ball();
    case Robot::car: return make_car();
    case Robot::drone: return make_drone();
    case Robot::ant: return make_ant();
  }
  return nullptr;
}

}  // namespace gdcbf::envs::bullet
