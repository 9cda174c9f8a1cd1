// Private to plant/bullet_car.cpp: the car's lean wheel joint and the cars'
// Bullet world (lean after its first step), split from the plant for size.
#pragma once

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace tl::car_detail {

// The wheel's joint, lean: what the 6-DOF joint below asks, written as its four
// rows (five at a travel limit) for Bullet's sequential-impulse solver. Frame A is
// the chassis frame at the hardpoint, turned by the steer angle about chassis z;
// the wheel's centre stays on A's z axis (rows along A's x and y) and its axle
// along A's y (rows about A's x and z, the hinge's form); travel along z is free
// between -rebound and +bump, where a one-sided row stops it. Jacobians as
// Bullet's point-to-point and hinge joints write them: for a direction d,
// J = [d, r_A x d, -d, -(r_B x d)], right-hand side erp/dt times the error.
class WheelJoint final : public btTypedConstraint {
 public:
  WheelJoint(btRigidBody& chassis, btRigidBody& wheel, const btVector3& hardpoint, double rebound, double bump)
      : btTypedConstraint(D6_CONSTRAINT_TYPE, chassis, wheel), hardpoint_(hardpoint), rebound_(rebound), bump_(bump) {}
  void set_steer(double delta) {
    cos_ = std::cos(delta);
    sin_ = std::sin(delta);
  }
  void getInfo1(btConstraintInfo1* info) override {
    frame();
    info->m_numConstraintRows = limit_ != 0 ? 5 : 4;
    info->nub = 6 - info->m_numConstraintRows;
  }
  void getInfo2(btConstraintInfo2* info) override {
    const double k = info->fps * info->erp;
    const int skip = info->rowskip;
    const btVector3 rel = p_b_ - p_a_;  // wheel centre from the hardpoint, world
    const btVector3 r_a = p_b_ - m_rbA.getCenterOfMassPosition();  // A's material point at the wheel centre
    auto linear = [&](int row, const btVector3& d, double error) {
      const btVector3 ja = r_a.cross(d);
      for (int c = 0; c < 3; ++c) {
        info->m_J1linearAxis[row * skip + c] = d[c];
        info->m_J1angularAxis[row * skip + c] = ja[c];
        info->m_J2linearAxis[row * skip + c] = -d[c];
        info->m_J2angularAxis[row * skip + c] = 0.0;  // the wheel's centre is its centre of mass
      }
      info->m_constraintError[row * skip] = k * error;
    };
    auto angular = [&](int row, const btVector3& d, double error) {
      for (int c = 0; c < 3; ++c) {
        info->m_J1angularAxis[row * skip + c] = d[c];
        info->m_J2angularAxis[row * skip + c] = -d[c];
      }
      info->m_constraintError[row * skip] = k * error;
    };
    linear(0, x_a_, rel.dot(x_a_));
    linear(1, y_a_, rel.dot(y_a_));
    const btVector3 u = y_a_.cross(m_rbB.getWorldTransform().getBasis().getColumn(1));  // axle misalignment
    angular(2, x_a_, u.dot(x_a_));
    angular(3, z_a_, u.dot(z_a_));
    if (limit_ != 0) {
      const double z = rel.dot(z_a_);
      linear(4, z_a_, limit_ > 0 ? z - bump_ : z + rebound_);
      // Only push back into the travel: at the bump the wheel down and the chassis
      // up (impulse >= 0 along z_A on the chassis), at full rebound the reverse.
      info->m_lowerLimit[4 * skip] = limit_ > 0 ? 0.0 : -SIMD_INFINITY;
      info->m_upperLimit[4 * skip] = limit_ > 0 ? SIMD_INFINITY : 0.0;
    }
  }
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0.0; }

 private:
  void frame() {
    const btTransform& ta = m_rbA.getCenterOfMassTransform();
    const btMatrix3x3& b = ta.getBasis();
    const btVector3 cx = b.getColumn(0), cy = b.getColumn(1);
    z_a_ = b.getColumn(2);
    x_a_ = cx * cos_ + cy * sin_;
    y_a_ = cy * cos_ - cx * sin_;
    p_a_ = ta * hardpoint_;
    p_b_ = m_rbB.getCenterOfMassPosition();
    const double z = (p_b_ - p_a_).dot(z_a_);
    limit_ = z > bump_ ? 1 : (z < -rebound_ ? -1 : 0);
  }

  btVector3 hardpoint_;
  double rebound_, bump_;
  double cos_ = 1.0, sin_ = 0.0;
  btVector3 x_a_, y_a_, z_a_, p_a_, p_b_;
  int limit_ = 0;
};

// The solver, recording what the island manager hands it while recording (the
// world's first step): the bodies and joints of each call, in that order.
//
// Mirror symmetry: a sequential-impulse (Gauss-Seidel) sweep is not symmetric under
// left-right mirroring: the front-left joint's rows see the chassis before the
// front-right's impulses, the front-right's see it after the front-left's, so a
// symmetric car on a symmetric road leaves the solver with left and right a few ulp
// to 1e-10 apart, and the control laws amplify that (docs/sensors.md, "Mirror
// symmetry"). With each car's left/right joint pairs registered, a group is solved
// twice from the same velocities, in its order and in the mirrored order (every
// left joint swapped with its right twin), and the bodies get the mean of the two
// results. The mirror image of the first sweep is exactly the second sweep of the
// mirrored car (the same operations on mirrored numbers), and a + b = b + a, so the
// mean is exactly mirror-equivariant: a mirrored car gets the mirrored velocities bit
// for bit, a symmetric car stays symmetric bit for bit.
class IslandRecorder final : public btSequentialImpulseConstraintSolver {
 public:
  struct Island {
    std::vector<btCollisionObject*> bodies;
    std::vector<btTypedConstraint*> joints;
  };
  btScalar solveGroup(btCollisionObject** bodies, int n_bodies, btPersistentManifold** manifolds, int n_manifolds,
                      btTypedConstraint** joints, int n_joints, const btContactSolverInfo& info, btIDebugDraw* draw,
                      btDispatcher* dispatcher) override {
    if (recording_) {
      islands_.push_back({{bodies, bodies + n_bodies}, {joints, joints + n_joints}});
      contacts_ += n_manifolds;
    }
    if (twin_.empty() || n_manifolds != 0 || n_joints == 0)
      return btSequentialImpulseConstraintSolver::solveGroup(bodies, n_bodies, manifolds, n_manifolds, joints, n_joints,
                                                             info, draw, dispatcher);
    // The mirrored order; a joint without a twin keeps its place.
    mirrored_.assign(joints, joints + n_joints);
    bool any = false;
    for (auto& j : mirrored_)
      for (const auto& [a, b] : twin_)
        if (j == a || j == b) {
          j = j == a ? b : a;
          any = true;
          break;
        }
    if (!any)
      return btSequentialImpulseConstraintSolver::solveGroup(bodies, n_bodies, manifolds, n_manifolds, joints, n_joints,
                                                             info, draw, dispatcher);
    const auto n = static_cast<std::size_t>(n_bodies);
    saved_.resize(2 * n);
    first_.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i)
      if (btRigidBody* b = btRigidBody::upcast(bodies[i])) {
        saved_[2 * i] = b->getLinearVelocity();
        saved_[2 * i + 1] = b->getAngularVelocity();
      }
    btSequentialImpulseConstraintSolver::solveGroup(bodies, n_bodies, manifolds, n_manifolds, joints, n_joints, info, draw, dispatcher);
    for (std::size_t i = 0; i < n; ++i)
      if (btRigidBody* b = btRigidBody::upcast(bodies[i])) {
        first_[2 * i] = b->getLinearVelocity();
        first_[2 * i + 1] = b->getAngularVelocity();
        b->setLinearVelocity(saved_[2 * i]);
        b->setAngularVelocity(saved_[2 * i + 1]);
      }
    const btScalar r = btSequentialImpulseConstraintSolver::solveGroup(bodies, n_bodies, manifolds, n_manifolds, mirrored_.data(),
                                                                       n_joints, info, draw, dispatcher);
    for (std::size_t i = 0; i < n; ++i)
      if (btRigidBody* b = btRigidBody::upcast(bodies[i])) {
        b->setLinearVelocity((first_[2 * i] + b->getLinearVelocity()) * btScalar(0.5));
        b->setAngularVelocity((first_[2 * i + 1] + b->getAngularVelocity()) * btScalar(0.5));
      }
    return r;
  }
  /// Register a left joint and its mirror twin (the same axle's right joint).
  void add_twin(btTypedConstraint* left, btTypedConstraint* right) { twin_.push_back({left, right}); }
  void remove_twin(btTypedConstraint* left) {
    twin_.erase(std::remove_if(twin_.begin(), twin_.end(), [&](const auto& p) { return p.first == left; }), twin_.end());
  }
  bool recording_ = false;
  int contacts_ = 0;
  std::vector<Island> islands_;

 private:
  std::vector<std::pair<btTypedConstraint*, btTypedConstraint*>> twin_;
  std::vector<btTypedConstraint*> mirrored_;
  std::vector<btVector3> saved_, first_;
};

// The cars' world, lean after its first step, as the quarter car's (bullet_quarter_car.cpp):
// the cars collide with nothing (tires are force elements, the rays are cast against
// each car's road object directly), so no AABB update, broadphase, narrowphase,
// predictive contacts or island building; the islands the first, full step handed
// the solver (one a car, or batches of them) are handed straight to the same solver
// with the same settings, in the same order. Stays full if that step saw a contact
// or did not account for every joint. Cars are added before the first step.
class CarWorld final : public btDiscreteDynamicsWorld {
 public:
  CarWorld(btDispatcher* d, btBroadphaseInterface* b, IslandRecorder* s, btCollisionConfiguration* c)
      : btDiscreteDynamicsWorld(d, b, s, c), recorder_(s) {}

 protected:
  void performDiscreteCollisionDetection() override {
    if (!lean_) btDiscreteDynamicsWorld::performDiscreteCollisionDetection();
  }
  void createPredictiveContacts(btScalar dt) override {
    if (!lean_) btDiscreteDynamicsWorld::createPredictiveContacts(dt);
  }
  void calculateSimulationIslands() override {
    if (!lean_) btDiscreteDynamicsWorld::calculateSimulationIslands();
  }
  // The base class damps the velocities (the cars' damping is 0: a factor of
  // exactly 1, two pow() a body) and predicts each body's transform into its
  // interpolation transform, which only continuous collision detection and
  // motion states read (the cars use neither) and integrateTransforms overwrites.
  void predictUnconstraintMotion(btScalar dt) override {
    if (!lean_) btDiscreteDynamicsWorld::predictUnconstraintMotion(dt);
  }
  void solveConstraints(btContactSolverInfo& info) override {
    if (!lean_) {
      const bool first = !stepped_;
      stepped_ = true;
      recorder_->recording_ = first;
      btDiscreteDynamicsWorld::solveConstraints(info);
      recorder_->recording_ = false;
      std::size_t joints = 0;
      for (const auto& isl : recorder_->islands_) joints += isl.joints.size();
      lean_ = first && recorder_->contacts_ == 0 && joints > 0 && joints == static_cast<std::size_t>(getNumConstraints());
      return;
    }
    m_constraintSolver->prepareSolve(getNumCollisionObjects(), 0);
    for (auto& isl : recorder_->islands_)
      m_constraintSolver->solveGroup(isl.bodies.data(), static_cast<int>(isl.bodies.size()), nullptr, 0, isl.joints.data(),
                                     static_cast<int>(isl.joints.size()), info, m_debugDrawer, m_dispatcher1);
    m_constraintSolver->allSolved(info, m_debugDrawer);
  }

 private:
  IslandRecorder* recorder_;
  bool lean_ = false, stepped_ = false;
};

// Bullet's side of one world of cars. The cars have no contacts, so the collision
// configuration's pools are kept small (the defaults allocate and clear 4096
// manifolds and algorithms, ~1 ms a world).
inline btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo ci;
  ci.m_defaultMaxPersistentManifoldPoolSize = 16;
  ci.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return ci;
}


}  // namespace tl::car_detail

namespace tl {

struct CarWorldContext {
  btDefaultCollisionConfiguration config{car_detail::small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  car_detail::IslandRecorder solver;
  car_detail::CarWorld world{&dispatcher, &broadphase, &solver, &config};
};

}  // namespace tl
