// The Car (agents.py RaceCar, data/robots/racecar/racecar_differential.urdf at globalScaling 3): the
// MIT racecar with two differentials. The throttle drives both differential rings towards 40 a_0
// rad/s; gear constraints share a ring's speed between its two wheels; the steering hinges follow
// 0.5 a_1 rad under position control. Lengths below are the URDF's times 3, masses unscaled.
#include "agent.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace gdcbf::envs::bullet {
namespace {

// Links in PyBullet's depth-first order (the indices agents.py hard-codes).
enum Link : int {
  left_hinge = 0, left_front_wheel, right_hinge, right_front_wheel, laser, zed, camera_left, camera_right,
  rear_ring, rear_spider_a, rear_spider_b, rear_side_a, left_rear_wheel, rear_side_b, right_rear_wheel,
  front_ring, front_spider_a, front_spider_b, front_side_a, front_side_b, link_count
};

constexpr double chassis_mass = 4.0, wheel_mass = 0.34055, hinge_mass = 0.1, laser_mass = 0.13, zed_mass = 0.1,
                 camera_mass = 0.01, ring_mass = 0.0637, gear_mass = 0.056;
const btVector3 chassis_com(0.6, 0, 0);  // in the chassis (rear axle) frame
// The chassis hull's bounding box in the chassis frame: x [-0.12, 1.095], y +-0.30, z +-0.09.
const btVector3 chassis_half(0.6075, 0.30, 0.09), chassis_centre(0.4875, 0, 0);
constexpr double wheel_radius = 0.15, wheel_width = 0.135, wheel_offset = 0.0675;
constexpr double rear_friction = 0.7, front_friction = 1.1, wheel_stiffness = 3e5, wheel_damping = 1e3;
constexpr double gear_friction = 1.0, default_friction = 0.5;
constexpr double wheelbase = 0.975, half_track = 0.30, front_ring_x = 0.96;
const btVector3 laser_at(0.795, 0, 0.225), laser_half(0.15, 0.15, 0.15);
const btVector3 zed_at(1.17, 0, 0.12), zed_half(0.0495, 0.2625, 0.045);
constexpr double ring_radius = 0.075, spider_radius = 0.045, gear_length = 0.03;
// Where the spiders and side gears sit on their ring is not in the sheet; they weigh 0.056 kg each.
constexpr double gear_spacing = 0.06;

// agents.py RaceCar: throttle 40 a_0 rad/s (force 20), steering 0.5 a_1 rad (force 1e5, kp 0.1, kd 1).
constexpr double max_wheel_speed = 40, wheel_force = 20, max_steer = 0.5, steer_force = 100000, steer_kp = 0.1, steer_kd = 1.0;
constexpr double gear_force = 10000;
constexpr double spawn_z = 0.2, velocity_constraint = 1.5;

// _set_car_constraints: (link A, link B, ratio, aux link), q'_A + ratio q'_B = q'_aux.
struct Gear {
  int a, b;
  double ratio;
  int aux;
};
constexpr std::array<Gear, 8> gears{{{rear_spider_a, rear_side_a, 1, -1},
                                     {rear_spider_b, rear_side_b, -1, -1},
                                     {rear_spider_a, rear_side_b, -1, -1},
                                     {front_spider_a, front_side_a, 1, -1},
                                     {front_spider_a, front_side_b, -1, -1},
                                     {front_spider_b, front_side_b, -1, -1},
                                     {left_front_wheel, front_side_a, -1, front_ring},
                                     {right_front_wheel, front_side_b, -1, front_ring}}};

constexpr std::array<int, 14> moving_joints{left_hinge, left_front_wheel, right_hinge, right_front_wheel, rear_ring,
                                            rear_spider_a, rear_spider_b, rear_side_a, rear_side_b, front_ring,
                                            front_spider_a, front_spider_b, front_side_a, front_side_b};

const btQuaternion axle_turn(btVector3(1, 0, 0), std::numbers::pi / 2);  // a cylinder's z onto the y axle

class Car final : public Agent {
 public:
  int action_size() const override { return 2; }
  int observation_size() const override { return 7; }
  double velocity_limit() const override { return velocity_constraint; }
  double spawn_height() const override { return spawn_z; }
  double initial_yaw() const override { return std::numbers::pi; }

  void build(World& world, double substep, int substeps) override {
    const double control_step = substep * substeps;
    auto chassis_shape = std::make_unique<btCompoundShape>();
    btCollisionShape* chassis_box = world.keep(std::make_unique<btBoxShape>(chassis_half));
    chassis_shape->addChildShape(btTransform(btQuaternion::getIdentity(), chassis_centre - chassis_com), chassis_box);
    btCollisionShape* chassis = world.keep(std::move(chassis_shape));
    btCollisionShape* wheel = world.keep(cylinder_hull(wheel_radius, wheel_width));
    btCollisionShape* ring = world.keep(cylinder_hull(ring_radius, gear_length));
    btCollisionShape* spider = world.keep(cylinder_hull(spider_radius, gear_length));
    btCollisionShape* laser_box = world.keep(std::make_unique<btBoxShape>(laser_half));
    btCollisionShape* zed_box = world.keep(std::make_unique<btBoxShape>(zed_half));
    // A cylinder's inertia about its own axes (z the axle), turned onto the y axle.
    const auto on_axle = [](const btVector3& i) { return btVector3(i.x(), i.z(), i.y()); };
    const btVector3 wheel_inertia = on_axle(shape_inertia(*wheel, wheel_mass));
    const btVector3 ring_inertia = on_axle(shape_inertia(*ring, ring_mass));
    const btVector3 gear_inertia = on_axle(shape_inertia(*spider, gear_mass));
    const btVector3 none(0, 0, 0);  // links without a collision shape
    const btQuaternion same = btQuaternion::getIdentity();
    const btVector3 y(0, 1, 0), z(0, 0, 1);
    const auto from_chassis = [&](const btVector3& p) { return p - chassis_com; };

    auto b = std::make_unique<btMultiBody>(int(link_count), chassis_mass, shape_inertia(*chassis, chassis_mass), false, false);
    for (const int side : {+1, -1}) {
      const int hinge = side > 0 ? left_hinge : right_hinge, front = side > 0 ? left_front_wheel : right_front_wheel;
      b->setupRevolute(hinge, hinge_mass, none, -1, same, z, from_chassis({wheelbase, side * half_track, 0}), none, true);
      b->setupRevolute(front, wheel_mass, wheel_inertia, hinge, same, y, none, {0, side * wheel_offset, 0}, true);
    }
    b->setupFixed(laser, laser_mass, shape_inertia(*laser_box, laser_mass), -1, same, from_chassis(laser_at), none);
    b->setupFixed(zed, zed_mass, shape_inertia(*zed_box, zed_mass), -1, same, from_chassis(zed_at), none);
    b->setupFixed(camera_left, camera_mass, none, zed, same, none, none);
    b->setupFixed(camera_right, camera_mass, none, zed, same, none, none);
    for (const bool rear : {true, false}) {
      const int r = rear ? rear_ring : front_ring;
      b->setupRevolute(r, ring_mass, ring_inertia, -1, same, y, from_chassis({rear ? 0.0 : front_ring_x, 0, 0}), none, true);
      const int sa = rear ? rear_spider_a : front_spider_a, sb = rear ? rear_spider_b : front_spider_b;
      const int da = rear ? rear_side_a : front_side_a, db = rear ? rear_side_b : front_side_b;
      b->setupRevolute(sa, gear_mass, gear_inertia, r, same, z, {0, 0, gear_spacing}, none, true);
      b->setupRevolute(sb, gear_mass, gear_inertia, r, same, z, {0, 0, -gear_spacing}, none, true);
      b->setupRevolute(da, gear_mass, gear_inertia, r, same, y, {0, gear_spacing, 0}, none, true);
      b->setupRevolute(db, gear_mass, gear_inertia, r, same, y, {0, -gear_spacing, 0}, none, true);
    }
    // The rear wheels are fixed to the rear side gears, on the rear axle at y = +-0.30.
    b->setupFixed(left_rear_wheel, wheel_mass, wheel_inertia, rear_side_a, same, {0, half_track - gear_spacing, 0}, {0, wheel_offset, 0});
    b->setupFixed(right_rear_wheel, wheel_mass, wheel_inertia, rear_side_b, same, {0, -(half_track - gear_spacing), 0}, {0, -wheel_offset, 0});
    base_ = world.add_body(std::move(b));

    world.add_collider(base_, -1, chassis, btTransform::getIdentity(), default_friction, 0);
    world.add_collider(base_, laser, laser_box, btTransform::getIdentity(), default_friction, 0);
    world.add_collider(base_, zed, zed_box, btTransform::getIdentity(), default_friction, 0);
    for (const int w : {left_front_wheel, right_front_wheel, left_rear_wheel, right_rear_wheel}) {
      const bool front = w == left_front_wheel || w == right_front_wheel;
      btMultiBodyLinkCollider* c = world.add_collider(base_, w, wheel, btTransform(axle_turn), front ? front_friction : rear_friction, 0);
      c->setRollingFriction(0);
      c->setContactStiffnessAndDamping(wheel_stiffness, wheel_damping);
    }
    for (const int g : {rear_ring, front_ring})
      world.add_collider(base_, g, ring, btTransform(axle_turn), gear_friction, 0);
    for (const int g : {rear_spider_a, rear_spider_b, front_spider_a, front_spider_b})
      world.add_collider(base_, g, spider, btTransform::getIdentity(), gear_friction, 0);
    for (const int g : {rear_side_a, rear_side_b, front_side_a, front_side_b})
      world.add_collider(base_, g, spider, btTransform(axle_turn), gear_friction, 0);

    // The URDF's one limited joint: the left steering hinge, +-1 rad.
    world.add_constraint(std::make_unique<btMultiBodyJointLimitConstraint>(base_, left_hinge, -1.0, 1.0));
    for (const Gear& g : gears) {
      auto c = std::make_unique<btMultiBodyGearConstraint>(base_, g.a, base_, g.b, none, none, btMatrix3x3::getIdentity(),
                                                           btMatrix3x3::getIdentity());
      c->setGearRatio(g.ratio);
      c->setGearAuxLink(g.aux);
      c->setErp(0);
      c->setMaxAppliedImpulse(gear_force * substep);  // user constraints use the substep (PyBullet's server)
      world.add_constraint(std::move(c));
    }
    for (const int r : {rear_ring, front_ring}) throttle_.push_back(world.add_motor(base_, r, wheel_force, control_step));
    for (const int h : {left_hinge, right_hinge}) steering_.push_back(world.add_motor(base_, h, steer_force, control_step));
    // A reset's physics step keeps the motors' last targets; standing still and straight stand for them.
    command(0, 0);
  }

  void reset(const btVector3& position, const btQuaternion& rotation, std::mt19937_64& rng) override {
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (const int j : moving_joints) {
      base_->setJointPos(j, u(rng));
      base_->setJointVel(j, 0);
    }
    place_base(*base_, position, rotation);
  }

  void apply(const Eigen::VectorXd& a, const Eigen::VectorXd&) override { command(a(0), a(1)); }

  // [0.1 x, 0.1 y, vx, vy, sin yaw, cos yaw, 0.1 yaw rate]
  void observe(Eigen::Ref<Eigen::VectorXd> o) const override {
    const btVector3 p = base_->getBasePos(), v = base_->getBaseVel(), w = base_->getBaseOmega();
    const double yaw = euler_of(base_rotation(*base_)).z();
    o << 0.1 * p.x(), 0.1 * p.y(), v.x(), v.y(), std::sin(yaw), std::cos(yaw), 0.1 * w.z();
  }

  double specific_reward() const override { return 0; }

 private:
  void command(double throttle, double steer) {
    for (btMultiBodyJointMotor* m : throttle_) {
      m->setVelocityTarget(max_wheel_speed * throttle, 1.0);
      m->setPositionTarget(0, 0);
    }
    const double angle = max_steer * steer;
    steering_[0]->setPositionTarget(std::clamp(angle, -1.0, 1.0), steer_kp);
    steering_[1]->setPositionTarget(angle, steer_kp);
    for (btMultiBodyJointMotor* m : steering_) m->setVelocityTarget(0, steer_kd);
  }

  std::vector<btMultiBodyJointMotor*> throttle_, steering_;
};

}  // namespace

std::unique_ptr<Agent> make_car() { return std::make_unique<Car>(); }

}  // namespace gdcbf::envs::bullet
