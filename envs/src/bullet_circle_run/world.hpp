// The Featherstone world PyBullet's physics server builds (PhysicsServerCommandProcessor's
// createEmptyDynamicsWorld, then bullet_safety_gym's setPhysicsEngineParameter), the static ground and
// walls of the Circle and Run worlds, and the helpers the agents share: colliders with URDF2Bullet's
// collision filter, joint motors with PyBullet's impulse rule, contact queries, and PyBullet's Euler
// conversions. Private to gdcbf::envs; rebuilt at every reset (a fresh world is PyBullet's
// restoreState of the first reset's snapshot).
#pragma once

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <memory>
#include <vector>

namespace gdcbf::envs::bullet {

enum class Ground { octagon, plane };  // Circle's plane15 with eight walls; Run's plane250

// Every shape of the URDF and MJCF importers carries a 0.001 m margin (BulletUrdfImporter.cpp).
constexpr double shape_margin = 0.001;

class World {
 public:
  explicit World(Ground ground);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // One control step: `substeps` substeps of `substep` seconds. Forces and joint torques set before it
  // act on every substep and are cleared once at its end (BT_USE_VIRTUAL_CLEARFORCES_AND_GRAVITY).
  void step(double substep, int substeps);

  btCollisionShape* keep(std::unique_ptr<btCollisionShape> shape);  // margin set to shape_margin
  // Adds a dynamic multibody (finalised, never sleeping, no self-collision: loadURDF without
  // URDF_USE_SELF_COLLISION) and takes ownership.
  btMultiBody* add_body(std::unique_ptr<btMultiBody> body);
  // A collider for the base (link -1) or a link, offset `local` from that link's centre of mass.
  btMultiBodyLinkCollider* add_collider(btMultiBody* body, int link, btCollisionShape* shape, const btTransform& local,
                                        double friction, double restitution);
  // A velocity/position motor on a one-dof joint as PyBullet's setJointMotorControl2 makes it: its
  // maximal impulse is force x control step (PyBullet uses the whole step, not the substep, so the
  // torque per substep reaches force x substeps).
  btMultiBodyJointMotor* add_motor(btMultiBody* body, int link, double force, double control_step);
  void add_constraint(std::unique_ptr<btMultiBodyConstraint> constraint);

  // Whether `object` has at least one contact point with the ground in the last substep's manifolds
  // (PyBullet's getContactPoints(bodyA, 0, linkA)).
  bool touches_ground(const btCollisionObject* object);

  btMultiBodyDynamicsWorld& dynamics() { return world_; }

 private:
  void add_static_box(const btVector3& half, const btTransform& at, double friction, double restitution);

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  btMultiBodyConstraintSolver solver_;
  btMultiBodyDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &configuration_};
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBody>> bodies_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  const btCollisionObject* ground_ = nullptr;
};

// Places a multibody's base centre of mass at `position` with orientation `rotation` (base to world),
// at rest, and updates its colliders (resetBasePositionAndOrientation + resetBaseVelocity).
void place_base(btMultiBody& body, const btVector3& position, const btQuaternion& rotation);
btQuaternion base_rotation(const btMultiBody& body);  // base to world, as getBasePositionAndOrientation

// pybullet.c's getEulerFromQuaternion (roll, pitch, yaw) and getQuaternionFromEuler.
btVector3 euler_of(const btQuaternion& q);
btQuaternion quaternion_of_euler(double roll, double pitch, double yaw);

// A <cylinder> of the URDF importer: a 32-gon prism convex hull about the local z axis.
std::unique_ptr<btCollisionShape> cylinder_hull(double radius, double length);
// The inertia PyBullet gives a link of one collision shape whose frame is its inertial frame
// (btCollisionShape::calculateLocalInertia, margins included).
btVector3 shape_inertia(const btCollisionShape& shape, double mass);

}  // namespace gdcbf::envs::bullet
