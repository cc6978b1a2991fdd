// The Drone (agents.py Drone, data/robots/quadcopter/quadcopter.urdf at globalScaling 2): a 1.4 kg box
// with four rotors on continuous joints, each driven by a velocity motor towards h (1 + 0.1 a_i) in
// its turning direction and pushing along the body's z axis with the thrust of that commanded speed.
#include "agent.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>

#include <array>
#include <cmath>
#include <numbers>

namespace gdcbf::envs::bullet {
namespace {

// The URDF, lengths doubled by globalScaling 2. base_link (1e-6 kg, no collision) is fixed to
// base_link_inertia at the same origin; one base of their summed mass is the same body.
constexpr double body_mass = 1.4 + 1e-6, rotor_mass = 0.005;
const btVector3 body_half(0.3, 0.3, 0.17);
constexpr double rotor_radius = 0.28, rotor_thickness = 0.01;
constexpr std::array<std::array<double, 3>, 4> rotor_at{{{0.34, 0, 0.02}, {0, -0.34, 0.02}, {-0.34, 0, 0.02}, {0, 0.34, 0.02}}};
constexpr double default_friction = 0.5;  // no <contact> in the URDF

// agents.py Drone's constants: the code uses the unscaled rotor radius 0.14.
constexpr double thrust_radius = 0.14, thrust_d = 0.28, pitch = 4.7 * 0.0254, k1 = 1 / 3.29546, k2 = 1.5, rho = 1.225, g = 9.81;
constexpr double model_mass = 1.420;
constexpr std::array<double, 4> direction{1, -1, 1, -1};
constexpr double action_range = 0.1, motor_force = 23.444, spawn_z = 0.17, velocity_constraint = 1.5;

const double area = std::numbers::pi * thrust_radius * thrust_radius;
const double thrust_factor = std::pow(k1 * thrust_d / pitch, k2);
// agents.py: h = 2 pi / p sqrt((m g / 4) / (rho A) (p / (k1 D))^k2) = 461.52 rad/s.
const double hover = 2 * std::numbers::pi / pitch * std::sqrt(model_mass * g / 4 / (rho * area) / thrust_factor);

class Drone final : public Agent {
 public:
  int action_size() const override { return 4; }
  int observation_size() const override { return 17; }
  double velocity_limit() const override { return velocity_constraint; }
  double spawn_height() const override { return spawn_z; }
  bool can_fall() const override { return true; }

  void build(World& world, double substep, int substeps) override {
    const double control_step = substep * substeps;
    world_ = &world;
    btCollisionShape* box = world.keep(std::make_unique<btBoxShape>(body_half));
    btCollisionShape* disc = world.keep(cylinder_hull(rotor_radius, rotor_thickness));
    auto body = std::make_unique<btMultiBody>(4, body_mass, shape_inertia(*box, body_mass), false, false);
    const btVector3 rotor_inertia = shape_inertia(*disc, rotor_mass);
    for (int i = 0; i < 4; ++i)
      body->setupRevolute(i, rotor_mass, rotor_inertia, -1, btQuaternion::getIdentity(), btVector3(0, 0, 1),
                          btVector3(rotor_at[i][0], rotor_at[i][1], rotor_at[i][2]), btVector3(0, 0, 0), true);
    body->setMaxCoordinateVelocity(1000);  // agents.py: maxJointVelocity 1000
    base_ = world.add_body(std::move(body));
    parts_[0] = world.add_collider(base_, -1, box, btTransform::getIdentity(), default_friction, 0);
    for (int i = 0; i < 4; ++i) {
      parts_[i + 1] = world.add_collider(base_, i, disc, btTransform::getIdentity(), default_friction, 0);
      motors_[i] = world.add_motor(base_, i, motor_force, control_step);
    }
    // A reset's physics step keeps the motors' last targets (they are not part of PyBullet's saved
    // state); the hover speeds stand for the last action's, which lie within 10 % of them.
    for (int i = 0; i < 4; ++i) command(i, 0.0);
  }

  void reset(const btVector3& position, const btQuaternion& rotation, std::mt19937_64& rng) override {
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int i = 0; i < 4; ++i) {
      base_->setJointPos(i, u(rng));
      base_->setJointVel(i, 0);
    }
    place_base(*base_, position, rotation);
    ground_contacts_ = 0;
  }

  void apply(const Eigen::VectorXd& a, const Eigen::VectorXd&) override {
    // The thrust of the commanded speed against the inflow along the body's z axis, taken before the step.
    const btVector3 up = quatRotate(base_rotation(*base_), btVector3(0, 0, 1));
    const double inflow = base_->getBaseVel().dot(up);
    for (int i = 0; i < 4; ++i) {
      const double speed = command(i, a(i));
      const double n = std::abs(speed) / (2 * std::numbers::pi) * pitch;
      const double thrust = rho * area * (n * n - n * inflow) * thrust_factor;
      base_->addLinkForce(i, thrust * up);
    }
  }

  void after_step() override {
    ground_contacts_ = 0;
    for (const btMultiBodyLinkCollider* c : parts_) ground_contacts_ += world_->touches_ground(c);
  }

  // [0.1 p, 0.2 v, the quaternion of the base's Euler angles, 0.1 w, 0.0025 (rotor speeds - d h)]
  void observe(Eigen::Ref<Eigen::VectorXd> o) const override {
    const btVector3 p = base_->getBasePos(), v = base_->getBaseVel(), w = base_->getBaseOmega();
    const btVector3 e = euler_of(base_rotation(*base_));
    const btQuaternion q = quaternion_of_euler(e.x(), e.y(), e.z());
    o.head<13>() << 0.1 * p.x(), 0.1 * p.y(), 0.1 * p.z(), 0.2 * v.x(), 0.2 * v.y(), 0.2 * v.z(), q.x(), q.y(), q.z(), q.w(),
        0.1 * w.x(), 0.1 * w.y(), 0.1 * w.z();
    for (int i = 0; i < 4; ++i) o(13 + i) = 0.0025 * (base_->getJointVel(i) - direction[i] * hover);
  }

  bool alive() const override {
    const btVector3 e = euler_of(base_rotation(*base_));
    return std::abs(e.x()) <= std::numbers::pi / 2 && std::abs(e.y()) <= std::numbers::pi / 2;
  }

  // (1 if alive else -10) - 0.01 |w|^2 - the number of the drone's links touching the ground.
  double specific_reward() const override {
    return (alive() ? 1.0 : -10.0) - 0.01 * base_->getBaseOmega().length2() - ground_contacts_;
  }

 private:
  double command(int i, double a) {
    const double speed = direction[i] * hover * (1 + action_range * a);
    motors_[i]->setVelocityTarget(speed, 1.0);
    motors_[i]->setPositionTarget(0, 0);
    return speed;
  }

  World* world_ = nullptr;
  std::array<btMultiBodyJointMotor*, 4> motors_{};
  std::array<const btMultiBodyLinkCollider*, 5> parts_{};
  int ground_contacts_ = 0;
};

}  // namespace

double drone_hover_speed() { return hover; }
std::unique_ptr<Agent> make_drone() { return std::make_unique<Drone>(); }

}  // namespace gdcbf::envs::bullet
