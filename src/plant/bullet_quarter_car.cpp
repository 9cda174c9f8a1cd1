// The quarter car on Bullet, two formulations of the same mechanism.
//
// `bullet` (the default, reduced coordinates): the mechanism has three degrees of
// freedom (x, z of the car and the wheel's spin about the axle), so it is one
// rigid body: the wheel, carrying the whole mass M in translation (chassis and
// wheel move together in x and z) and its spin inertia J about +y. The chassis
// pose follows from it (hub_offset above the hub, no pitch). Nothing needs a
// joint solve: each tick the body's own integrator runs (btRigidBody::
// integrateVelocities, the position step of predictIntegratedTransform: what
// btSimpleDynamicsWorld does for a body without contacts, less the unread
// orientation), semi-implicit Euler. The brake and drive torques act on the wheel; their reactions on
// the chassis are carried by the no-pitch condition, as in the hinge model.
//
// `bullet_hinge` (the cross-check): a chassis body and a wheel rigid body joined
// by a revolute joint (btHingeConstraint about the axle, +y). The chassis moves
// in x and z, the wheel in x and z and spins about y; the road is a static plane.
// Both formulations agree with each other and with the ODE plant
// (tests/src/quarter_car_test.cpp).
// Bullet generates no contacts between the car and the road: the tire is a
// force element. Each physics tick, before Bullet integrates:
//   1. ray cast from the hub onto the road: contact point and tire deflection,
//   2. F_z from the tire's vertical stiffness and damping,
//   3. slip from the bodies' velocities, transient slip, Magic Formula (force_element),
//   4. F_x applied at the patch (the effective rolling radius r below the hub),
//      so the wheel torque -r F_x comes from the geometry; F_rr at the hub plus
//      its moment, F_air on the chassis, drive and brake torques on the wheel
//      (reactions on the chassis),
//   5. one Bullet step of dt (stepSimulation(dt, 0): applied forces are cleared
//      once per call, so one call per tick keeps them from piling up).
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>

#include "plants.hpp"

namespace tl {
namespace {

constexpr int kGroupRoad = 1;
constexpr int kGroupCar = 2;

// The state both formulations report: the car at (x, z) with speed v, the wheel
// spinning at omega with its hub at `hub`.
void set_state(PlantState& s, const QuarterCarParams& p, const ContactState& ts, double x, double z, double v,
               double omega, const btVector3& hub) {
  s.x = x;
  s.z = z;
  s.v = v;
  auto& w = s.wheels[0];
  w.omega = omega;
  w.speed = p.radius * w.omega;
  w.ground_speed = s.v;
  w.slip = kinematic_slip(s.v, w.speed);
  w.transient_slip = ts.transient.slip;
  w.position = {hub.x(), hub.y(), hub.z()};
}

// F_z of the vertical tire spring and damper for a deflection (m) and its rate
// (m/s, compression positive); the tire never pulls.
double tire_load(const QuarterCarParams& p, double deflection, double rate) {
  return deflection > 0.0 ? std::max(0.0, p.kz * deflection + p.cz * rate) : 0.0;
}

// The tick's forces on the wheel body: F_x at the effective rolling radius below
// the hub along the road normal (so the wheel's moment -r F_x comes from the
// geometry), F_z along the normal, -F_rr (the paper's form) plus other_fx (N, +x)
// at the hub, and the axle torque: drive, viscous friction, the rolling-resistance
// moment and the brake. `arm`: the patch from the hub, -normal r (m).
void apply_to_wheel(btRigidBody& wheel, const QuarterCarParams& p, const ContactForces& f, const btVector3& normal,
                    const btVector3& arm, double fz, double other_fx, double drive, double omega) {
  wheel.applyForce(btVector3(f.fx, 0, 0), arm);
  wheel.applyCentralForce(normal * fz + btVector3(-f.f_rr_vehicle + other_fx, 0, 0));
  wheel.applyTorque(btVector3(0, drive - p.viscous * omega - p.radius * f.f_rr + f.brake, 0));
}

// Standstill: the body at rest, exactly, at the pose t (the one it had when the tick began).
void hold_at_rest(btRigidBody& b, const btTransform& t) {
  b.setLinearVelocity(btVector3(0, 0, 0));
  b.setAngularVelocity(btVector3(0, 0, 0));
  b.setCenterOfMassTransform(t);  // also the interpolation transform and velocities
}

// After a tick of dt: the time, the acceleration over it and the tick's forces.
void record_tick(PlantState& s, const ContactForces& f, double fz, double mu, double v_before, double dt) {
  s.t += dt;
  s.a = (s.v - v_before) / dt;
  s.air_drag = f.f_air;
  auto& w = s.wheels[0];
  w.spin_angle += w.omega * dt;
  w.fx = f.fx;
  w.fz = fz;
  w.mu = mu;
  w.brake_torque = f.brake;
  w.rolling_resistance = f.f_rr;
}

// The quarter car's world. The car collides with nothing (the tire is a force
// element found by a ray cast), so a tick needs none of Bullet's collision
// pipeline: no AABB update, broadphase pairs or narrowphase, no predictive
// contacts, no islands. What is left is what integrates the bodies, unchanged:
// forces to velocities, the hinge solved by the same sequential-impulse solver
// with the same settings, velocities to transforms (stepSimulation(dt, 0)).
class LeanWorld final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  /// The one island: the bodies and the joint that tie them, in the order the island manager gives them.
  void set_island(btCollisionObject* a, btCollisionObject* b, btTypedConstraint* joint) {
    bodies_[0] = a;
    bodies_[1] = b;
    joint_ = joint;
  }

 protected:
  void performDiscreteCollisionDetection() override {}
  void createPredictiveContacts(btScalar) override {}
  void calculateSimulationIslands() override {}
  void solveConstraints(btContactSolverInfo& info) override {
    m_constraintSolver->prepareSolve(2, 0);
    m_constraintSolver->solveGroup(bodies_, 2, nullptr, 0, &joint_, 1, info, m_debugDrawer, m_dispatcher1);
    m_constraintSolver->allSolved(info, m_debugDrawer);
  }

 private:
  btCollisionObject* bodies_[2] = {nullptr, nullptr};
  btTypedConstraint* joint_ = nullptr;
};

// Reduced coordinates: one body (see the top of the file).
class BulletQuarterCar final : public Plant {
 public:
  explicit BulletQuarterCar(const Scenario& sc);
  const PlantState& state() const override { return s_; }
  void step(std::span<const WheelActuation> act, double steer, double dt) override;
  std::string name() const override { return "bullet"; }

 private:
  void read_state();

  QuarterCarParams p_;
  Road road_;
  std::size_t mu_cursor_ = 0;  // the road's schedule cursor (Road::mu)
  ContactState ts_;
  PlantState s_;
  double hub_offset_ = 0.3;  // chassis centre of mass above the hub, m (the pose only)
  double omega_n_ = 0.0;     // sqrt(kz / M), rad/s: the tire's vertical spring under M
  btStaticPlaneShape road_shape_{btVector3(0, 0, 1), 0};
  btVector3 patch_arm_;  // the patch from the hub, -normal r (m): the road plane is fixed
  btCylinderShape wheel_shape_{btVector3(0.3, 0.1, 0.3)};
  std::unique_ptr<btRigidBody> wheel_;
};

BulletQuarterCar::BulletQuarterCar(const Scenario& sc) : p_(quarter_car_params(sc)), road_(sc.road) {
  s_.wheels.resize(1);
  const double r = p_.radius;
  const double fz0 = p_.mass * p_.gravity;
  const double hub_z = r - fz0 / p_.kz;  // static deflection: F_z = M g at rest
  wheel_shape_ = btCylinderShape(btVector3(r, 0.1, r));  // axis along y
  // Translation carries M; the spin axis carries J. The other two axes never
  // turn (angular factor), their inertia only has to be positive.
  const double i_axle = p_.inertia;
  const btVector3 inertia(0.5 * i_axle, i_axle, 0.5 * i_axle);
  btTransform tw = btTransform::getIdentity();
  tw.setOrigin(btVector3(0, 0, hub_z));
  btRigidBody::btRigidBodyConstructionInfo wi(p_.mass, nullptr, &wheel_shape_, inertia);
  wi.m_startWorldTransform = tw;
  wheel_ = std::make_unique<btRigidBody>(wi);
  wheel_->setLinearFactor(btVector3(1, 0, 1));
  wheel_->setAngularFactor(btVector3(0, 1, 0));
  wheel_->setDamping(0, 0);
  wheel_->setGravity(btVector3(0, 0, -p_.gravity));
  wheel_->setLinearVelocity(btVector3(sc.initial_speed, 0, 0));
  wheel_->setAngularVelocity(btVector3(0, sc.initial_speed / r, 0));

  omega_n_ = std::sqrt(p_.kz / p_.mass);
  patch_arm_ = -road_shape_.getPlaneNormal() * r;
  s_.v = sc.initial_speed;
  s_.wheels[0].fz = fz0;
  s_.wheels[0].mu = road_.mu(0.0, 0.0);
  read_state();
}

void BulletQuarterCar::read_state() {
  const btVector3& xw = wheel_->getCenterOfMassPosition();
  set_state(s_, p_, ts_, xw.x(), xw.z() + hub_offset_, wheel_->getLinearVelocity().x(), wheel_->getAngularVelocity().y(), xw);
}

// Flattened: the force element and the tire below it inline into the tick (no calls,
// no forces passed through memory; the same operations in the same order).
[[gnu::flatten]] void BulletQuarterCar::step(std::span<const WheelActuation> acts, double /*steer*/, double dt) {
  const WheelActuation& act = acts[0];
  const btVector3 hub = wheel_->getCenterOfMassPosition();
  const btVector3 hub_vel = wheel_->getLinearVelocity();
  const double omega = wheel_->getAngularVelocity().y();
  const double r = p_.radius;

  // 1-2. Contact and normal load: the ray from the hub along -z, r + 0.5 long,
  // against the road plane n.x = d in closed form (the plane is the road).
  const btVector3& normal = road_shape_.getPlaneNormal();
  const double height = normal.dot(hub) - road_shape_.getPlaneConstant();  // hub above the plane, m
  const double along = normal.z() > 0.0 ? height / normal.z() : -1.0;       // ray length to the plane, m
  double fz = 0.0;
  btVector3 contact = hub - btVector3(0, 0, r);
  if (along >= 0.0 && along <= r + 0.5) {
    contact = hub - btVector3(0, 0, along);
    const double deflection = r - height;
    fz = tire_load(p_, deflection, -hub_vel.dot(normal));
  }

  // 3. Tire, rolling resistance, drag, brake.
  const double mu = road_.mu(s_.t, contact.x(), 0.0, mu_cursor_);
  const ContactForces f = force_element(p_, ts_, hub_vel.x(), omega, fz, mu, act.brake_torque, act.drive_torque, dt);

  // 4. Apply; the drag too (the body carries the chassis).
  apply_to_wheel(*wheel_, p_, f, normal, patch_arm_, fz, -f.f_air, act.drive_torque, omega);

  // 5. Integrate: forces to velocities, velocities to the position: the origin step of
  // predictIntegratedTransform (btTransformUtil::integrateTransform, the same doubles).
  // The orientation is not integrated: nothing reads it (the spin angle is summed in the
  // state), and the inverse inertia it would rotate meets torques about y alone, whose
  // row (0, 1/J, 0) a rotation about y leaves as it is (docs/benchmarks.md, issue 11).
  const double v_before = hub_vel.x();
  wheel_->applyGravity();
  wheel_->integrateVelocities(dt);
  // Standstill (force_element.hpp): every speed within the band, the body is at rest
  // and stays where it is; else the velocity moves the position (only: the orientation
  // is not read, and only torques about y act on the spin).
  const btVector3 vel = wheel_->getLinearVelocity();
  const double band = standstill_speed(p_, dt);
  const double wn_dt = omega_n_ * dt;
  if (within_standstill(vel.x(), hub_vel.x(), band) && within_standstill_spring(vel.z(), hub_vel.z(), band, wn_dt) &&
      within_standstill(r * wheel_->getAngularVelocity().y(), r * omega, band)) {
    hold_at_rest(*wheel_, wheel_->getCenterOfMassTransform());
  } else {
    // In place: origin + v dt, the doubles setWorldTransform of a copy would store (no copy
    // of the basis; the body's update revision, which only collision caches read, stays).
    wheel_->getWorldTransform().getOrigin() += vel * dt;
  }
  wheel_->clearForces();

  read_state();
  record_tick(s_, f, fz, mu, v_before, dt);
}

// The hinge formulation (see the top of the file).
class BulletHingeQuarterCar final : public Plant {
 public:
  explicit BulletHingeQuarterCar(const Scenario& sc);
  ~BulletHingeQuarterCar() override;
  const PlantState& state() const override { return s_; }
  void step(std::span<const WheelActuation> act, double steer, double dt) override;
  std::string name() const override { return "bullet_hinge"; }

 private:
  void read_state();

  QuarterCarParams p_;
  Road road_;
  std::size_t mu_cursor_ = 0;  // the road's schedule cursor (Road::mu)
  ContactState ts_;
  PlantState s_;
  double hub_offset_ = 0.3;  // chassis centre of mass above the hub, m

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  LeanWorld world_{&dispatcher_, &broadphase_, &solver_, &config_};
  btStaticPlaneShape road_shape_{btVector3(0, 0, 1), 0};
  btBoxShape chassis_shape_{btVector3(1.0, 0.5, 0.3)};
  std::unique_ptr<btCylinderShape> wheel_shape_;
  std::unique_ptr<btRigidBody> road_body_, chassis_, wheel_;
  std::unique_ptr<btHingeConstraint> hinge_;
};

BulletHingeQuarterCar::BulletHingeQuarterCar(const Scenario& sc) : p_(quarter_car_params(sc)), road_(sc.road) {
  s_.wheels.resize(1);
  world_.setGravity(btVector3(0, 0, -p_.gravity));
  world_.getSolverInfo().m_numIterations = sc.sim.solver_iterations.value_or(10);
  const double r = p_.radius;
  const double fz0 = p_.mass * p_.gravity;
  const double hub_z = r - fz0 / p_.kz;  // static deflection: F_z = M g at rest

  road_body_ = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &road_shape_));
  world_.addRigidBody(road_body_.get(), kGroupRoad, kGroupRoad);

  const double mc = p_.mass - p_.wheel_mass;
  btVector3 chassis_inertia;
  chassis_shape_.calculateLocalInertia(mc, chassis_inertia);
  btTransform tc = btTransform::getIdentity();
  tc.setOrigin(btVector3(0, 0, hub_z + hub_offset_));
  btRigidBody::btRigidBodyConstructionInfo ci(mc, nullptr, &chassis_shape_, chassis_inertia);
  ci.m_startWorldTransform = tc;
  chassis_ = std::make_unique<btRigidBody>(ci);
  chassis_->setLinearFactor(btVector3(1, 0, 1));
  chassis_->setAngularFactor(btVector3(0, 0, 0));

  wheel_shape_ = std::make_unique<btCylinderShape>(btVector3(r, 0.1, r));  // axis along y
  const double i_axle = p_.inertia;
  const btVector3 wheel_inertia(0.5 * i_axle + p_.wheel_mass * 0.01 / 12.0, i_axle, 0.5 * i_axle + p_.wheel_mass * 0.01 / 12.0);
  btTransform tw = btTransform::getIdentity();
  tw.setOrigin(btVector3(0, 0, hub_z));
  btRigidBody::btRigidBodyConstructionInfo wi(p_.wheel_mass, nullptr, wheel_shape_.get(), wheel_inertia);
  wi.m_startWorldTransform = tw;
  wheel_ = std::make_unique<btRigidBody>(wi);
  wheel_->setLinearFactor(btVector3(1, 0, 1));
  wheel_->setAngularFactor(btVector3(0, 1, 0));

  for (btRigidBody* b : {chassis_.get(), wheel_.get()}) {
    b->setActivationState(DISABLE_DEACTIVATION);
    b->setDamping(0, 0);
    b->setLinearVelocity(btVector3(sc.initial_speed, 0, 0));
    world_.addRigidBody(b, kGroupCar, 0);  // collides with nothing: the tire is a force element
  }
  wheel_->setAngularVelocity(btVector3(0, sc.initial_speed / r, 0));

  btVector3 pivot_c(0, 0, -hub_offset_), pivot_w(0, 0, 0), axis(0, 1, 0);
  hinge_ = std::make_unique<btHingeConstraint>(*chassis_, *wheel_, pivot_c, pivot_w, axis, axis);
  world_.addConstraint(hinge_.get(), true);
  world_.set_island(chassis_.get(), wheel_.get(), hinge_.get());

  s_.v = sc.initial_speed;
  s_.wheels[0].fz = fz0;
  s_.wheels[0].mu = road_.mu(0.0, 0.0);
  read_state();
}

BulletHingeQuarterCar::~BulletHingeQuarterCar() {
  world_.removeConstraint(hinge_.get());
  world_.removeRigidBody(wheel_.get());
  world_.removeRigidBody(chassis_.get());
  world_.removeRigidBody(road_body_.get());
}

void BulletHingeQuarterCar::read_state() {
  const btVector3 xc = chassis_->getCenterOfMassPosition();
  set_state(s_, p_, ts_, xc.x(), xc.z(), chassis_->getLinearVelocity().x(), wheel_->getAngularVelocity().y(),
            wheel_->getCenterOfMassPosition());
}

void BulletHingeQuarterCar::step(std::span<const WheelActuation> acts, double /*steer*/, double dt) {
  const WheelActuation& act = acts[0];
  const btVector3 hub = wheel_->getCenterOfMassPosition();
  const btVector3 hub_vel = wheel_->getLinearVelocity();
  const double omega = wheel_->getAngularVelocity().y();
  const double r = p_.radius;

  // 1-2. Contact and normal load.
  // Against the road object directly: the same ray and callback as world.rayTest, without the broadphase walk.
  const btVector3 ray_to = hub - btVector3(0, 0, r + 0.5);
  btCollisionWorld::ClosestRayResultCallback ray(hub, ray_to);
  ray.m_collisionFilterGroup = kGroupRoad;
  ray.m_collisionFilterMask = kGroupRoad;
  btTransform from_t = btTransform::getIdentity(), to_t = btTransform::getIdentity();
  from_t.setOrigin(hub);
  to_t.setOrigin(ray_to);
  btCollisionWorld::rayTestSingle(from_t, to_t, road_body_.get(), &road_shape_, road_body_->getWorldTransform(), ray);
  double fz = 0.0;
  btVector3 normal(0, 0, 1);
  btVector3 contact = hub - btVector3(0, 0, r);
  if (ray.hasHit()) {
    normal = ray.m_hitNormalWorld;
    contact = ray.m_hitPointWorld;
    const double deflection = r - (hub - contact).dot(normal);
    fz = tire_load(p_, deflection, -hub_vel.dot(normal));
  }

  // 3. Tire, rolling resistance, drag, brake.
  const double mu = road_.mu(s_.t, contact.x(), 0.0, mu_cursor_);
  const ContactForces f = force_element(p_, ts_, hub_vel.x(), omega, fz, mu, act.brake_torque, act.drive_torque, dt);

  // 4. Apply; the drag on the chassis, the reactions of drive and brake too.
  apply_to_wheel(*wheel_, p_, f, normal, -normal * p_.radius, fz, 0.0, act.drive_torque, omega);
  chassis_->applyTorque(btVector3(0, -(act.drive_torque + f.brake), 0));  // reactions (no chassis pitch here)
  chassis_->applyCentralForce(btVector3(-f.f_air, 0, 0));

  // 5. Integrate.
  const btVector3 chassis_vel = chassis_->getLinearVelocity();
  const double v_before = chassis_vel.x();
  const btTransform pose_c = chassis_->getCenterOfMassTransform(), pose_w = wheel_->getCenterOfMassTransform();
  world_.stepSimulation(dt, 0);
  // Standstill (force_element.hpp): every speed of both bodies within the band, the car is
  // at rest where the tick found it.
  const double band = standstill_speed(p_, dt);
  const btVector3 vc = chassis_->getLinearVelocity(), vw = wheel_->getLinearVelocity();
  const double wn_dt = std::sqrt(p_.kz / p_.mass) * dt;  // the tire's vertical spring under M
  if (within_standstill(vc.x(), chassis_vel.x(), band) && within_standstill_spring(vc.z(), chassis_vel.z(), band, wn_dt) &&
      within_standstill(vw.x(), hub_vel.x(), band) && within_standstill_spring(vw.z(), hub_vel.z(), band, wn_dt) &&
      within_standstill(r * wheel_->getAngularVelocity().y(), r * omega, band)) {
    hold_at_rest(*chassis_, pose_c);
    hold_at_rest(*wheel_, pose_w);
  }

  read_state();
  record_tick(s_, f, fz, mu, v_before, dt);
}

}  // namespace

std::unique_ptr<Plant> make_bullet_quarter_car(const Scenario& sc) { return std::make_unique<BulletQuarterCar>(sc); }
std::unique_ptr<Plant> make_bullet_hinge_quarter_car(const Scenario& sc) { return std::make_unique<BulletHingeQuarterCar>(sc); }

}  // namespace tl
