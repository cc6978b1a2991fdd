// The Ant (agents.py MJCFAgent and Ant, data/robots/mujoco/ant.xml as PyBullet's MJCF importer builds
// it): a torso sphere with four legs of three capsules, eight hinges driven by torques 250 a N m.
#include "agent.hpp"

#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include <array>
#include <cmath>
#include <numbers>

namespace gdcbf::envs::bullet {
namespace {

// ant.xml. The importer ignores the geoms' density 5: mass is 1000 kg/m^3 x volume.
constexpr double density = 1000, torso_radius = 0.25, capsule_radius = 0.08, friction = 1.5;
constexpr double spawn_z = 0.75;  // the torso's pos in ant.xml
constexpr double degree = std::numbers::pi / 180;
struct Leg {
  double dx, dy;                      // the hip-side capsules run from (0, 0, 0) to (dx, dy, 0), the foot to twice that
  std::array<double, 3> ankle_axis;   // unnormalised, as in the file
  double ankle_low, ankle_high;       // rad
};
// In the file's body order: front_left, front_right, back (left), right_back.
constexpr std::array<Leg, 4> legs{{{0.2, 0.2, {-1, 1, 0}, 30 * degree, 100 * degree},
                                   {-0.2, 0.2, {1, 1, 0}, -100 * degree, -30 * degree},
                                   {-0.2, -0.2, {-1, 1, 0}, -100 * degree, -30 * degree},
                                   {0.2, -0.2, {1, 1, 0}, 30 * degree, 100 * degree}}};
constexpr double hip_limit = 40 * degree;
constexpr double torque_scale = 2.5 * 100;  // max_force 2.5 x power coefficient 100 (agents.py Ant)
constexpr double velocity_constraint = 1.5, alive_height = 0.26;

double capsule_mass(double length) {
  const double r = capsule_radius;
  return density * (std::numbers::pi * r * r * length + 4.0 / 3.0 * std::numbers::pi * r * r * r);
}

// A capsule from the origin to (dx, dy, 0) in its link's frame, the importer's compound of one child.
std::unique_ptr<btCompoundShape> capsule_along(World& world, double dx, double dy) {
  const double length = std::hypot(dx, dy);
  btCollisionShape* capsule = world.keep(std::make_unique<btCapsuleShapeX>(capsule_radius, length));
  auto compound = std::make_unique<btCompoundShape>();
  const btQuaternion turn(btVector3(0, 0, 1), std::atan2(dy, dx));
  compound->addChildShape(btTransform(turn, btVector3(dx / 2, dy / 2, 0)), capsule);
  return compound;
}

class Ant final : public Agent {
 public:
  int action_size() const override { return 8; }
  int observation_size() const override { return 33; }
  double velocity_limit() const override { return velocity_constraint; }
  double spawn_height() const override { return spawn_z; }
  bool can_fall() const override { return true; }

  void build(World& world, double, int) override {
    world_ = &world;
    btCollisionShape* torso = world.keep(std::make_unique<btSphereShape>(torso_radius));
    const double torso_mass = density * 4.0 / 3.0 * std::numbers::pi * std::pow(torso_radius, 3);
    // Per leg three links: the capsule fixed to the torso, the hip's, the ankle's (the foot). Each
    // link's inertial frame is its body frame (the file has no <inertial>), and a compound's inertia
    // is that of its bounding box (btCompoundShape::calculateLocalInertia).
    std::array<btCollisionShape*, 12> shapes{};
    std::array<double, 12> masses{};
    for (int k = 0; k < 4; ++k) {
      const Leg& leg = legs[k];
      for (int part = 0; part < 3; ++part) {
        const double scale = part == 2 ? 2.0 : 1.0;
        shapes[3 * k + part] = world.keep(capsule_along(world, scale * leg.dx, scale * leg.dy));
        masses[3 * k + part] = capsule_mass(scale * std::hypot(leg.dx, leg.dy));
      }
    }
    auto body = std::make_unique<btMultiBody>(12, torso_mass, shape_inertia(*torso, torso_mass), false, false);
    for (int k = 0; k < 4; ++k) {
      const Leg& leg = legs[k];
      const btVector3 reach(leg.dx, leg.dy, 0);
      const int base = 3 * k;
      body->setupFixed(base, masses[base], shape_inertia(*shapes[base], masses[base]), -1, btQuaternion::getIdentity(),
                       btVector3(0, 0, 0), btVector3(0, 0, 0));
      body->setupRevolute(base + 1, masses[base + 1], shape_inertia(*shapes[base + 1], masses[base + 1]), base,
                          btQuaternion::getIdentity(), btVector3(0, 0, 1), reach, btVector3(0, 0, 0), false);
      const btVector3 axis = btVector3(leg.ankle_axis[0], leg.ankle_axis[1], leg.ankle_axis[2]).normalized();
      body->setupRevolute(base + 2, masses[base + 2], shape_inertia(*shapes[base + 2], masses[base + 2]), base + 1,
                          btQuaternion::getIdentity(), axis, reach, btVector3(0, 0, 0), false);
    }
    base_ = world.add_body(std::move(body));
    world.add_collider(base_, -1, torso, btTransform::getIdentity(), friction, 0);
    for (int link = 0; link < 12; ++link) {
      btMultiBodyLinkCollider* c = world.add_collider(base_, link, shapes[link], btTransform::getIdentity(), friction, 0);
      if (link % 3 == 2) feet_[link / 3] = c;
    }
    for (int i = 0; i < 8; ++i) {
      limits_[i] = joint_limits(i);
      world.add_constraint(std::make_unique<btMultiBodyJointLimitConstraint>(base_, link_of(i), limits_[i][0], limits_[i][1]));
    }
  }

  void reset(const btVector3& position, const btQuaternion& rotation, std::mt19937_64& rng) override {
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int k = 0; k < 4; ++k) {
      base_->setJointPos(3 * k + 1, u(rng));
      const double ankle = std::numbers::pi / 2 + u(rng);
      base_->setJointPos(3 * k + 2, legs[k].ankle_low > 0 ? ankle : -ankle);
      base_->setJointVel(3 * k + 1, 0);
      base_->setJointVel(3 * k + 2, 0);
    }
    place_base(*base_, position, rotation);
    feet_contact_.fill(0);  // not collected at a reset
  }

  void apply(const Eigen::VectorXd& a, const Eigen::VectorXd& raw) override {
    for (int i = 0; i < 8; ++i) base_->addJointTorque(link_of(i), torque_scale * a(i));
    raw_ = raw;
  }

  void after_step() override {
    for (int k = 0; k < 4; ++k) feet_contact_[k] = world_->touches_ground(feet_[k]) ? 1.0 : 0.0;
  }

  // [0.1 p, 0.3 v, the base quaternion, 0.15 w, per motor ((q - mid) / (hi - lo), 0.05 q'), feet contacts]
  void observe(Eigen::Ref<Eigen::VectorXd> o) const override {
    const btVector3 p = base_->getBasePos(), v = base_->getBaseVel(), w = base_->getBaseOmega();
    const btQuaternion q = base_rotation(*base_);
    o.head<13>() << 0.1 * p.x(), 0.1 * p.y(), 0.1 * p.z(), 0.3 * v.x(), 0.3 * v.y(), 0.3 * v.z(), q.x(), q.y(), q.z(), q.w(),
        0.15 * w.x(), 0.15 * w.y(), 0.15 * w.z();
    for (int i = 0; i < 8; ++i) {
      o(13 + 2 * i) = 0.5 * relative_position(i);
      o(14 + 2 * i) = 0.05 * base_->getJointVel(link_of(i));
    }
    for (int k = 0; k < 4; ++k) o(29 + k) = feet_contact_[k];
  }

  bool alive() const override { return base_->getBasePos().z() > alive_height; }

  // alive +1 / -1, electricity -2 mean |a_i 0.1 q'_i|, stall -0.1 mean a_i^2, joints at limits -0.1
  // each; of the raw action (agents.py Ant), while the torque takes the clipped one.
  double specific_reward() const override {
    double electricity = 0, stall = 0;
    int at_limit = 0;
    for (int i = 0; i < 8; ++i) {
      electricity += std::abs(raw_(i) * 0.1 * base_->getJointVel(link_of(i)));
      stall += raw_(i) * raw_(i);
      at_limit += std::abs(relative_position(i)) > 0.99;
    }
    return (alive() ? 1.0 : -1.0) - 2.0 * electricity / 8 - 0.1 * stall / 8 - 0.1 * at_limit;
  }

 private:
  // Motor i in agents.py's order hip_1, ankle_1, hip_2, ...
  static int link_of(int i) { return 3 * (i / 2) + 1 + i % 2; }
  static std::array<double, 2> joint_limits(int i) {
    const Leg& leg = legs[i / 2];
    if (i % 2 == 0) return {-hip_limit, hip_limit};
    return {leg.ankle_low, leg.ankle_high};
  }
  // bases.py: 2 (q - mid) / (hi - lo)
  double relative_position(int i) const {
    const auto [lo, hi] = limits_[i];
    return 2 * (base_->getJointPos(link_of(i)) - 0.5 * (lo + hi)) / (hi - lo);
  }

  World* world_ = nullptr;
  std::array<std::array<double, 2>, 8> limits_{};
  std::array<const btMultiBodyLinkCollider*, 4> feet_{};
  std::array<double, 4> feet_contact_{};
  Eigen::VectorXd raw_ = Eigen::VectorXd::Zero(8);
};

}  // namespace

double ant_mass() {
  double total = density * 4.0 / 3.0 * std::numbers::pi * std::pow(torso_radius, 3);
  for (const Leg& leg : legs) total += 2 * capsule_mass(std::hypot(leg.dx, leg.dy)) + capsule_mass(2 * std::hypot(leg.dx, leg.dy));
  return total;
}
std::unique_ptr<Agent> make_ant() { return std::make_unique<Ant>(); }

}  // namespace gdcbf::envs::bullet
