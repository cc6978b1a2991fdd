#include "world.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <cmath>
#include <numbers>

namespace gdcbf::envs::bullet {
namespace {

// worlds.py and the plane URDFs: the planes' friction 0.8 and restitution 0.5 (changeDynamics), the
// walls' URDF default friction 0.5 and restitution 0.
constexpr double ground_friction = 0.8, ground_restitution = 0.5, wall_friction = 0.5;

// URDF2Bullet's filter: fixed bodies collide with dynamic ones only, dynamic ones with everything.
constexpr int static_group = int(btBroadphaseProxy::StaticFilter);
constexpr int static_mask = int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
constexpr int dynamic_group = int(btBroadphaseProxy::DefaultFilter);
constexpr int dynamic_mask = int(btBroadphaseProxy::AllFilter);

}  // namespace

World::World(Ground ground) {
  world_.setGravity(btVector3(0, 0, -9.81));
  btContactSolverInfo& info = world_.getSolverInfo();
  info.m_numIterations = 5;
  info.m_erp2 = 0.9;  // setDefaultContactERP(0.9)
  info.m_frictionERP = 0.2;
  info.m_linearSlop = 1e-5;
  info.m_warmstartingFactor = 0.1;
  info.m_leastSquaresResidualThreshold = 1e-7;
  world_.getDispatchInfo().m_deterministicOverlappingPairs = true;
  if (ground == Ground::octagon) {
    // plane15.urdf: a box 30 x 30 x 10 with its top at z = 0; eight walls 0.2 x 10 x 2 at distance 12.
    add_static_box({15, 15, 5}, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -5)), ground_friction, ground_restitution);
    for (int k = 0; k < 8; ++k) {
      const btQuaternion yaw(btVector3(0, 0, 1), k * std::numbers::pi / 4);
      add_static_box({0.1, 5, 1}, btTransform(yaw, quatRotate(yaw, btVector3(12, 0, 1))), wall_friction, 0.0);
    }
  } else {
    // plane250.urdf: a box 500 x 500 x 2 with its top at z = 0.
    add_static_box({250, 250, 1}, btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -1)), ground_friction, ground_restitution);
  }
  ground_ = colliders_.front().get();
}

World::~World() {
  for (auto& c : constraints_) world_.removeMultiBodyConstraint(c.get());
  for (auto& c : colliders_) world_.removeCollisionObject(c.get());
  for (auto& b : bodies_) world_.removeMultiBody(b.get());
}

void World::step(double substep, int substeps) { world_.stepSimulation(substep * substeps, substeps, substep); }

btCollisionShape* World::keep(std::unique_ptr<btCollisionShape> shape) {
  shape->setMargin(shape_margin);
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

void World::add_static_box(const btVector3& half, const btTransform& at, double friction, double restitution) {
  btCollisionShape* shape = keep(std::make_unique<btBoxShape>(half));
  auto body = std::make_unique<btMultiBody>(0, 0.0, btVector3(0, 0, 0), true, false);
  body->setBaseWorldTransform(at);
  body->finalizeMultiDof();
  world_.addMultiBody(body.get(), static_group, static_mask);
  auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), -1);
  collider->setCollisionShape(shape);
  collider->setWorldTransform(at);
  collider->setFriction(friction);
  collider->setRestitution(restitution);
  collider->setActivationState(DISABLE_DEACTIVATION);
  world_.addCollisionObject(collider.get(), static_group, static_mask);
  body->setBaseCollider(collider.get());
  colliders_.push_back(std::move(collider));
  bodies_.push_back(std::move(body));
}

btMultiBody* World::add_body(std::unique_ptr<btMultiBody> body) {
  body->setCanSleep(false);
  body->setHasSelfCollision(false);
  body->finalizeMultiDof();
  world_.addMultiBody(body.get());
  bodies_.push_back(std::move(body));
  return bodies_.back().get();
}

btMultiBodyLinkCollider* World::add_collider(btMultiBody* body, int link, btCollisionShape* shape, const btTransform& local,
                                             double friction, double restitution) {
  btCollisionShape* placed = shape;
  if (!(local == btTransform::getIdentity())) {
    auto compound = std::make_unique<btCompoundShape>();
    compound->addChildShape(local, shape);
    placed = keep(std::move(compound));
  }
  auto collider = std::make_unique<btMultiBodyLinkCollider>(body, link);
  collider->setCollisionShape(placed);
  collider->setFriction(friction);
  collider->setRestitution(restitution);
  collider->setActivationState(DISABLE_DEACTIVATION);
  world_.addCollisionObject(collider.get(), dynamic_group, dynamic_mask);
  if (link < 0)
    body->setBaseCollider(collider.get());
  else
    body->getLink(link).m_collider = collider.get();
  colliders_.push_back(std::move(collider));
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  return colliders_.back().get();
}

btMultiBodyJointMotor* World::add_motor(btMultiBody* body, int link, double force, double control_step) {
  auto motor = std::make_unique<btMultiBodyJointMotor>(body, link, 0.0, force * control_step);
  btMultiBodyJointMotor* raw = motor.get();
  add_constraint(std::move(motor));
  return raw;
}

void World::add_constraint(std::unique_ptr<btMultiBodyConstraint> constraint) {
  world_.addMultiBodyConstraint(constraint.get());
  constraint->finalizeMultiDof();
  constraints_.push_back(std::move(constraint));
}

bool World::touches_ground(const btCollisionObject* object) {
  for (int i = 0; i < dispatcher_.getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
    const bool pair = (m->getBody0() == object && m->getBody1() == ground_) || (m->getBody1() == object && m->getBody0() == ground_);
    if (pair && m->getNumContacts() > 0) return true;
  }
  return false;
}

void place_base(btMultiBody& body, const btVector3& position, const btQuaternion& rotation) {
  body.setBasePos(position);
  body.setWorldToBaseRot(rotation.inverse());
  body.setBaseVel(btVector3(0, 0, 0));
  body.setBaseOmega(btVector3(0, 0, 0));
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  body.forwardKinematics(scratch_q, scratch_m);
  body.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

btQuaternion base_rotation(const btMultiBody& body) { return body.getWorldToBaseRot().inverse(); }

btVector3 euler_of(const btQuaternion& q) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  const double sarg = -2 * (x * z - w * y);
  double roll = 0, pitch = 0, yaw = 0;
  if (sarg <= -0.99999) {
    roll = 0;
    pitch = -0.5 * std::numbers::pi;
    yaw = 2 * std::atan2(x, -y);
  } else if (sarg >= 0.99999) {
    roll = 0;
    pitch = 0.5 * std::numbers::pi;
    yaw = 2 * std::atan2(-x, y);
  } else {
    roll = std::atan2(2 * (y * z + w * x), w * w - x * x - y * y + z * z);
    pitch = std::asin(sarg);
    yaw = std::atan2(2 * (x * y + w * z), w * w + x * x - y * y - z * z);
  }
  return {roll, pitch, yaw};
}

btQuaternion quaternion_of_euler(double roll, double pitch, double yaw) {
  const double sp = std::sin(roll / 2), cp = std::cos(roll / 2);
  const double st = std::sin(pitch / 2), ct = std::cos(pitch / 2);
  const double ss = std::sin(yaw / 2), cs = std::cos(yaw / 2);
  btQuaternion q(sp * ct * cs - cp * st * ss, cp * st * cs + sp * ct * ss, cp * ct * ss - sp * st * cs, cp * ct * cs + sp * st * ss);
  return q.normalized();
}

std::unique_ptr<btCollisionShape> cylinder_hull(double radius, double length) {
  auto hull = std::make_unique<btConvexHullShape>();
  constexpr int sides = 32;
  for (int k = 0; k < sides; ++k) {
    const double angle = 2 * std::numbers::pi * k / sides;
    for (const double z : {-0.5 * length, 0.5 * length})
      hull->addPoint(btVector3(radius * std::cos(angle), radius * std::sin(angle), z), false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(shape_margin);
  return hull;
}

btVector3 shape_inertia(const btCollisionShape& shape, double mass) {
  btVector3 inertia(0, 0, 0);
  shape.calculateLocalInertia(mass, inertia);
  return inertia;
}

}  // namespace gdcbf::envs::bullet
