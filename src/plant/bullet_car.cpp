// The four-wheel car on Bullet. A chassis (sprung body: mass, full inertia,
// CG height) and four wheel rigid bodies, each joined to the chassis by a
// btGeneric6DofSpring2Constraint that leaves two degrees of freedom free: the
// wheel's travel along the chassis z axis (within the travel limits) and its
// spin about the axle. The front wheels steer by turning the constraint frame
// about the chassis z axis. The suspension spring, damper and anti-roll bars
// are explicit forces between the bodies, so their rates are exactly what the
// scenario says. Why this formulation, and what it measures: docs/vehicles.md.
//
// The tire is a force element, as for the quarter car: each physics tick,
// before Bullet integrates, for every wheel: ray cast from the hub onto the
// road (any grade), F_z from the tire's vertical stiffness and damping, slip
// ratio and slip angle from the contact-point velocity in the wheel frame,
// transient slips, combined-slip Magic Formula, forces applied at the patch
// (the effective rolling radius below the hub), rolling resistance, drive and
// brake torques (reactions on the chassis). Then one Bullet step.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "plants.hpp"
#include "tractionlab/plant/car_fleet.hpp"
#include "tractionlab/tire/combined.hpp"

namespace tl {
namespace {

constexpr int kGroupRoad = 1;
constexpr int kGroupCar = 2;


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

struct CarWheel {
  std::unique_ptr<btRigidBody> body;
  std::unique_ptr<WheelJoint> lean;                    // vehicle.wheel_joint: lean
  std::unique_ptr<btGeneric6DofSpring2Constraint> d6;  // vehicle.wheel_joint: generic6dof
  btTypedConstraint* joint = nullptr;                  // the one in the world
  btVector3 hardpoint;      // wheel centre at the static position, chassis frame
  btTransform frame_b;      // constraint frame in the wheel body
  double static_load = 0.0; // spring preload: the sprung weight on this corner, N
  const SuspensionSpec* susp = nullptr;
  bool front = false, left = false;
  ContactState contact;     // longitudinal transient slip and brake-held flag
  double lat_slip = 0.0;    // lateral transient slip s_y ~ tan(alpha'), 1
  double steer = 0.0;       // rad
  double spin = 0.0;        // integrated relative spin, rad
  double brake_out = 0.0;   // actuator state: brake torque after lag / rate limit, N m
  double z_rel = 0.0, z_rel_rate = 0.0;
};

// The solver, recording what the island manager hands it while recording (the
// world's first step): the bodies and joints of each call, in that order.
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
    return btSequentialImpulseConstraintSolver::solveGroup(bodies, n_bodies, manifolds, n_manifolds, joints, n_joints,
                                                           info, draw, dispatcher);
  }
  bool recording_ = false;
  int contacts_ = 0;
  std::vector<Island> islands_;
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
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo ci;
  ci.m_defaultMaxPersistentManifoldPoolSize = 16;
  ci.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return ci;
}

}  // namespace

struct CarWorldContext {
  btDefaultCollisionConfiguration config{small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  IslandRecorder solver;
  CarWorld world{&dispatcher, &broadphase, &solver, &config};
};

namespace {

class BulletCar final : public Plant {
 public:
  /// A car in its own world, or in `shared` (another car's world), started
  /// y_offset (m) to the left of the origin.
  explicit BulletCar(const Scenario& sc, CarWorldContext* shared = nullptr, double y_offset = 0.0);
  ~BulletCar() override;
  const PlantState& state() const override { return s_; }
  void step(std::span<const WheelActuation> act, double steer, double dt) override {
    apply_forces(act, steer, dt);
    ctx_->world.stepSimulation(dt, 0);
    after_step(dt);
  }
  std::string name() const override { return "bullet"; }
  /// The two halves of step(), around the world's step (for cars sharing a world).
  void apply_forces(std::span<const WheelActuation> act, double steer, double dt);
  void after_step(double dt) {
    s_.t += dt;
    read_state(dt);
  }

 private:
  void read_state(double dt);
  double brake_actuator(CarWheel& w, double command, double dt) const;

  const CarSpec& car_;
  QuarterCarParams tp_;  // tire, rolling resistance and drag numbers shared with the quarter car
  tire::LateralParams lat_;
  tire::CombinedParams comb_;
  tire::CombinedPeaks peaks_{};  // peak slips of tp_.tire and lat_, found once (tire/combined.hpp)
  double sigma_y_;
  double c_lat_ = 0.0;   // lateral low-speed damping, N s/m
  Road road_;
  double mass_, wheel_mass_, radius_, kt_, ct_;
  std::array<CarWheel, 4> w_;
  PlantState s_;
  btVector3 prev_vel_{0, 0, 0};
  double yaw_unwrapped_ = 0.0;

  std::unique_ptr<CarWorldContext> own_;  // the world, unless shared
  CarWorldContext* ctx_;
  btDiscreteDynamicsWorld& world_;
  std::unique_ptr<btStaticPlaneShape> road_shape_;
  std::unique_ptr<btBoxShape> chassis_shape_;
  std::unique_ptr<btCylinderShape> wheel_shape_;
  std::unique_ptr<btRigidBody> road_body_, chassis_;
};

btVector3 axis(const btTransform& t, int i) { return t.getBasis().getColumn(i); }

BulletCar::BulletCar(const Scenario& sc, CarWorldContext* shared, double y_offset)
    : car_(sc.vehicle.car),
      tp_(quarter_car_params(sc)),
      road_(sc.road),
      own_(shared ? nullptr : std::make_unique<CarWorldContext>()),
      ctx_(shared ? shared : own_.get()),
      world_(ctx_->world) {
  const auto& v = sc.vehicle;
  const auto& c = car_;
  lat_ = sc.tire.lat;
  comb_ = sc.tire.combined;
  peaks_ = tire::combined_peaks(tp_.tire, lat_);
  sigma_y_ = sc.tire.lateral_relaxation_length;
  mass_ = v.mass;
  wheel_mass_ = v.wheel_mass;
  radius_ = v.wheel_radius;
  kt_ = v.tire_vertical_stiffness;
  const double g = tp_.gravity;
  const double m_s = mass_ - 4.0 * wheel_mass_;
  const double L = c.wheelbase, a = c.cg_to_front, b = L - a;
  const double corner = mass_ * g / 4.0;
  ct_ = v.tire_vertical_damping ? *v.tire_vertical_damping : 0.5 * 2.0 * std::sqrt(kt_ * mass_ / 4.0);
  // Standstill patch springs, critically damped against a quarter of the car.
  {
    const double fz = corner;
    const double ck = tire::slip_stiffness(tp_.tire, fz, tp_.tire.mu0);
    if (sc.tire.damping_auto) tp_.transient.damping = tire::critical_damping(ck, tp_.transient.relaxation_length, mass_ / 4.0);
    const double ca = tire::cornering_stiffness(lat_, fz, lat_.mu0);
    c_lat_ = sc.tire.damping_auto ? tire::critical_damping(ca, sigma_y_, mass_ / 4.0) : tp_.transient.damping;
  }

  world_.setGravity(btVector3(0, 0, -g));
  // 5: with the lean joint the whole time series then equals a 50-iteration solve
  // to 1e-10 m (docs/benchmarks.md, tests/src/car_test.cpp); the 6-DOF joint keeps Bullet's 10.
  world_.getSolverInfo().m_numIterations = sc.sim.solver_iterations.value_or(c.wheel_joint == tl::WheelJoint::Lean ? 5 : 10);
  // The road: a plane through the origin rising `grade` per metre along +x.
  const double theta = std::atan(road_.grade);
  const btVector3 n_road(-std::sin(theta), 0, std::cos(theta));
  road_shape_ = std::make_unique<btStaticPlaneShape>(n_road, 0);
  road_body_ = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, road_shape_.get()));
  world_.addRigidBody(road_body_.get(), kGroupRoad, kGroupRoad);

  // Wheel positions relative to the whole-car CG (x forward, y left), and the
  // sprung body's CG, placed so the whole car's CG is at (a behind the front
  // axle, on the centre line, h above the ground).
  const double xw[4] = {a, a, -b, -b};
  const double yw[4] = {c.track_front / 2, -c.track_front / 2, c.track_rear / 2, -c.track_rear / 2};
  double xs = 0.0;  // sprung CG x relative to the whole CG
  for (double x : xw) xs -= wheel_mass_ * x;
  xs /= m_s;
  // Static loads per corner from the whole car's statics: F_front = M g b / (2 L).
  const double fz_front = mass_ * g * b / (2.0 * L), fz_rear = mass_ * g * a / (2.0 * L);
  const double hub_z[4] = {radius_ - fz_front / kt_, radius_ - fz_front / kt_, radius_ - fz_rear / kt_, radius_ - fz_rear / kt_};
  const double h_hub_mean = 0.5 * (hub_z[0] + hub_z[2]);
  const double hs = (mass_ * c.cg_height - 4.0 * wheel_mass_ * h_hub_mean) / m_s;  // sprung CG height

  // Initial pose: the car level with the road at the origin, heading +x.
  btTransform road_frame = btTransform::getIdentity();
  road_frame.setRotation(btQuaternion(btVector3(0, 1, 0), -theta));
  road_frame.setOrigin(btVector3(0, y_offset, 0));
  const btVector3 v0 = road_frame.getBasis() * btVector3(sc.initial_speed, 0, 0);

  chassis_shape_ = std::make_unique<btBoxShape>(btVector3(c.body_length / 2, c.body_width / 2, 0.3));
  btTransform tc = btTransform::getIdentity();
  tc.setOrigin(btVector3(xs, 0, hs));
  tc = road_frame * tc;
  btRigidBody::btRigidBodyConstructionInfo ci(m_s, nullptr, chassis_shape_.get(),
                                              btVector3(c.inertia_xx, c.inertia_yy, c.inertia_zz));
  ci.m_startWorldTransform = tc;
  chassis_ = std::make_unique<btRigidBody>(ci);
  chassis_->setLinearVelocity(v0);

  wheel_shape_ = std::make_unique<btCylinderShape>(btVector3(radius_, v.wheel_width / 2, radius_));
  const double i_axle = v.wheel_inertia;
  const double i_diam = 0.5 * i_axle + wheel_mass_ * v.wheel_width * v.wheel_width / 12.0;
  for (int i = 0; i < 4; ++i) {
    CarWheel& w = w_[static_cast<std::size_t>(i)];
    w.front = i < 2;
    w.left = (i % 2) == 0;
    w.susp = w.front ? &c.front : &c.rear;
    const double fz_static = w.front ? fz_front : fz_rear;
    w.static_load = fz_static - wheel_mass_ * g;  // the spring carries the corner less its wheel
    w.hardpoint = btVector3(xw[i] - xs, yw[i], hub_z[i] - hs);
    btTransform tw = btTransform::getIdentity();
    tw.setOrigin(btVector3(xw[i], yw[i], hub_z[i]));
    tw = road_frame * tw;
    btRigidBody::btRigidBodyConstructionInfo wi(wheel_mass_, nullptr, wheel_shape_.get(), btVector3(i_diam, i_axle, i_diam));
    wi.m_startWorldTransform = tw;
    w.body = std::make_unique<btRigidBody>(wi);
    w.body->setLinearVelocity(v0);
    w.body->setAngularVelocity(road_frame.getBasis() * btVector3(0, sc.initial_speed / radius_, 0));
    btTransform fa = btTransform::getIdentity();
    fa.setOrigin(w.hardpoint);
    w.frame_b = btTransform::getIdentity();
    // Rotation order X, Z, Y: the free spin (y) is the last angle, so it never meets the
    // +-90 degree singularity of the middle angle.
    if (c.wheel_joint == tl::WheelJoint::Generic6Dof) {
      w.d6 = std::make_unique<btGeneric6DofSpring2Constraint>(*chassis_, *w.body, fa, w.frame_b, RO_XZY);
      w.d6->setLinearLowerLimit(btVector3(0, 0, -w.susp->travel_rebound));
      w.d6->setLinearUpperLimit(btVector3(0, 0, w.susp->travel_bump));
      w.d6->setAngularLowerLimit(btVector3(0, 1, 0));  // y: lower > upper = free (spin)
      w.d6->setAngularUpperLimit(btVector3(0, -1, 0));
      w.joint = w.d6.get();
    } else {
      w.lean = std::make_unique<WheelJoint>(*chassis_, *w.body, w.hardpoint, w.susp->travel_rebound, w.susp->travel_bump);
      w.joint = w.lean.get();
    }
  }
  for (btRigidBody* body : {chassis_.get(), w_[0].body.get(), w_[1].body.get(), w_[2].body.get(), w_[3].body.get()}) {
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setDamping(0, 0);
    world_.addRigidBody(body, kGroupCar, 0);  // no contacts: tires are force elements
  }
  for (auto& w : w_) world_.addConstraint(w.joint, true);

  s_.wheels.resize(4);
  for (std::size_t i = 0; i < 4; ++i) {
    const btVector3 hub = w_[i].body->getCenterOfMassPosition();
    s_.wheels[i].mu = road_.mu(0.0, hub.x(), hub.y());
  }
  read_state(0.0);
  prev_vel_ = chassis_->getLinearVelocity();
  for (std::size_t i = 0; i < 4; ++i) s_.wheels[i].fz = (i < 2 ? fz_front : fz_rear);
}

BulletCar::~BulletCar() {
  for (auto& w : w_) world_.removeConstraint(w.joint);
  for (auto& w : w_) world_.removeRigidBody(w.body.get());
  world_.removeRigidBody(chassis_.get());
  world_.removeRigidBody(road_body_.get());
}

double BulletCar::brake_actuator(CarWheel& w, double command, double dt) const {
  // Hydraulic lag (first order) and rate limit of the wheel's brake torque.
  double target = command;
  if (car_.brake_lag > 0.0) target = w.brake_out + (command - w.brake_out) * (1.0 - std::exp(-dt / car_.brake_lag));
  if (car_.brake_rate_limit > 0.0) {
    const double dmax = car_.brake_rate_limit * dt;
    target = std::clamp(target, w.brake_out - dmax, w.brake_out + dmax);
  }
  w.brake_out = std::max(0.0, target);
  return w.brake_out;
}

void BulletCar::apply_forces(std::span<const WheelActuation> act, double steer, double dt) {
  const btTransform& tc = chassis_->getWorldTransform();
  const btVector3 zc = axis(tc, 2);
  const btVector3 omega_c = chassis_->getAngularVelocity();
  const btVector3 vel_c = chassis_->getLinearVelocity();
  const double r = radius_;
  const double steer_c = std::clamp(steer, -car_.max_steer, car_.max_steer);

  // Suspension travel first: the anti-roll bars need both sides.
  for (auto& w : w_) {
    const btVector3 hp = tc * w.hardpoint;
    const btVector3 hub = w.body->getCenterOfMassPosition();
    w.z_rel = (hub - hp).dot(zc);
    const btVector3 v_hp = vel_c + omega_c.cross(hp - tc.getOrigin());
    w.z_rel_rate = (w.body->getLinearVelocity() - v_hp).dot(zc);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    CarWheel& w = w_[i];
    const CarWheel& other = w_[i ^ 1U];  // the same axle's other wheel
    // Steering: turn the joint frame about the chassis z axis.
    if (w.front && w.steer != steer_c) {
      w.steer = steer_c;
      if (w.d6) {
        btTransform fa = btTransform::getIdentity();
        fa.setOrigin(w.hardpoint);
        fa.setRotation(btQuaternion(btVector3(0, 0, 1), w.steer));
        w.d6->setFrames(fa, w.frame_b);
      } else {
        w.lean->set_steer(w.steer);
      }
    }
    // Suspension: spring preload + rate, damper, anti-roll bar; compression positive.
    const SuspensionSpec& sp = *w.susp;
    const double f_susp = w.static_load + sp.stiffness * w.z_rel + sp.damping * w.z_rel_rate +
                          sp.anti_roll * (w.z_rel - other.z_rel);
    const btVector3 hp = tc * w.hardpoint;
    chassis_->applyForce(zc * f_susp, hp - tc.getOrigin());
    w.body->applyCentralForce(-zc * f_susp);

    // Contact: ray from the hub along -z of the chassis onto the road.
    const btTransform& tw = w.body->getWorldTransform();
    const btVector3 hub = tw.getOrigin();
    const btVector3 hub_vel = w.body->getLinearVelocity();
    const btVector3 omega_w = w.body->getAngularVelocity();
    const btVector3 a_axle = axis(tw, 1);
    // The road is the plane n.x = d (btStaticPlaneShape): the ray from the hub, r + 0.5
    // along -z of the chassis, meets it in closed form.
    const btVector3& n_road = road_shape_->getPlaneNormal();
    const double height = n_road.dot(hub) - road_shape_->getPlaneConstant();  // hub above the road, m
    const double closing = n_road.dot(zc);  // > 0: the ray runs down onto the road
    double fz = 0.0;
    btVector3 n = zc;
    double r_loaded = r;  // hub height over the road: the moment arm of the patch forces
    if (closing > 0.0 && height >= 0.0 && height <= (r + 0.5) * closing) {
      n = n_road;
      r_loaded = height;
      const double deflection = r - r_loaded;
      if (deflection > 0.0) fz = std::max(0.0, kt_ * deflection - ct_ * hub_vel.dot(n));
      r_loaded = std::min(r_loaded, r);
    }
    // Wheel frame on the road: forward f = a x n, lateral l = n x f (~ the axle).
    btVector3 f_dir = a_axle.cross(n);
    f_dir.normalize();
    const btVector3 l_dir = n.cross(f_dir);
    // The patch forces act on the road, the loaded radius below the hub; the slip is
    // kinematic, with the effective rolling radius r (eq. 6).
    const btVector3 patch_rel = -n * r_loaded;
    const btVector3 v_patch = hub_vel + omega_w.cross(patch_rel);
    const double v_x = hub_vel.dot(f_dir);         // hub speed along the heading
    const double omega_abs = omega_w.dot(a_axle);  // spin about the axle (the slip sees this)
    const double v_s = v_x - r * omega_abs;        // slip velocity with the rolling radius
    const double v_cy = v_patch.dot(l_dir);
    const double v_ref = std::max(std::abs(v_x), std::abs(r * omega_abs));
    const btVector3 patch_world = hub + patch_rel;
    const double mu = road_.mu(s_.t, patch_world.x(), patch_world.y());

    // Transient slips (tire/transient.hpp): longitudinal as the quarter car; lateral
    // sigma_y ds_y/dt + V* s_y = -v_cy, s_y ~ tan(alpha), with its own adhesion limit.
    tire::TransientState& ts = w.contact.transient;
    const double s_adh = (v_ref < tp_.transient.v_low && fz > 0.0) ? tire::adhesion_slip(tp_.tire, fz, mu) : 1.0;
    tire::advance(ts, tp_.transient, v_s, v_ref, dt, s_adh);
    {
      const double k = v_ref / sigma_y_;
      if (k * dt < 1e-9) w.lat_slip += -v_cy * dt / sigma_y_;
      else w.lat_slip = -v_cy / v_ref + (w.lat_slip + v_cy / v_ref) * std::exp(-k * dt);
      if (v_ref < tp_.transient.v_low && fz > 0.0) {
        const double ca = tire::cornering_stiffness(lat_, fz, mu);
        const double adh = ca > 0.0 ? std::min(1.0, tire::lateral_peak_force(lat_, fz, mu) / ca) : 1.0;
        const double lim = adh + 10.0 * v_ref / tp_.transient.v_low;
        w.lat_slip = std::clamp(w.lat_slip, -lim, lim);
      }
    }
    const double alpha = std::atan(w.lat_slip);
    tire::PlanarForces pf{};
    if (fz > 0.0) pf = tire::combined_forces(tp_.tire, lat_, comb_, peaks_, ts.slip, alpha, fz, mu);
    double fx = pf.fx, fy = pf.fy;
    // Low-speed damping, implicit (tire/transient.hpp), capped by friction.
    if (fz > 0.0) {
      const double cap = std::max(std::hypot(fx, fy), tire::peak_force(tp_.tire, fz, mu));
      const double m_d = w.contact.wheel_held ? mass_ / 4.0 : 1.0 / (4.0 / mass_ + r * r / tp_.inertia);
      const double cx = tire::low_speed_damping(tp_.transient, v_ref);
      if (cx > 0.0) fx = std::clamp(fx - cx / (1.0 + cx * dt / m_d) * v_s, -cap, cap);
      const double cyl = c_lat_ * (tire::low_speed_damping(tp_.transient, v_ref) / std::max(tp_.transient.damping, 1e-300));
      if (cyl > 0.0) fy = std::clamp(fy - cyl / (1.0 + cyl * dt * 4.0 / mass_) * v_cy, -cap, cap);
    }
    const double f_rr = (tp_.c1 + tp_.c2 * v_x * v_x) * fz * std::clamp(v_x / tp_.rr_speed, -1.0, 1.0);

    // Apply at the patch: the wheel's moment -r F_x about the axle comes from the geometry.
    w.body->applyForce(f_dir * fx + l_dir * fy, patch_rel);
    w.body->applyCentralForce(n * fz - f_dir * (tp_.rr_paper_form ? f_rr : 0.0));
    // Brake on the spin relative to the chassis (the knuckle), friction torque.
    const double omega_rel = (omega_w - omega_c).dot(a_axle);
    const double drive = act[i].drive_torque;
    const double torque_other = drive - tp_.viscous * omega_rel - r * f_rr - r_loaded * fx;
    const double cap_brake = brake_actuator(w, act[i].brake_torque, dt);
    const double brake = brake_friction_torque(omega_rel, torque_other, tp_.inertia, cap_brake, dt);
    const double hold = -tp_.inertia * (omega_rel + dt * torque_other / tp_.inertia) / dt;
    w.contact.wheel_held = cap_brake > 0.0 && std::abs(hold) <= cap_brake;
    const double axle_torque = drive - tp_.viscous * omega_rel - r * f_rr + brake;
    w.body->applyTorque(a_axle * axle_torque);
    chassis_->applyTorque(-a_axle * (drive - tp_.viscous * omega_rel + brake));

    WheelState& ws = s_.wheels[i];
    ws.fx = fx;
    ws.fy = fy;
    ws.fz = fz;
    ws.mu = mu;
    ws.brake_torque = brake;
    ws.rolling_resistance = f_rr;
    ws.transient_slip = ts.slip;
    ws.slip_angle = alpha;
    ws.steer = w.steer;
  }
  // Drag on the chassis, against its velocity along its heading.
  const btVector3 xc = axis(tc, 0);
  const double v_fwd = vel_c.dot(xc);
  const double f_air = tp_.air_drag * v_fwd * v_fwd * std::clamp(v_fwd / tp_.rr_speed, -1.0, 1.0);
  chassis_->applyCentralForce(-xc * f_air);
  s_.air_drag = f_air;

  prev_vel_ = chassis_->getLinearVelocity();
}

void BulletCar::read_state(double dt) {
  const btTransform& tc = chassis_->getWorldTransform();
  const btVector3 xc = axis(tc, 0), yc = axis(tc, 1), zc = axis(tc, 2);
  const btVector3 vel = chassis_->getLinearVelocity();
  const btVector3 omega_c = chassis_->getAngularVelocity();
  // Whole-car CG position from the bodies.
  btVector3 cg = chassis_->getCenterOfMassPosition() * chassis_->getMass();
  for (const auto& w : w_) cg += w.body->getCenterOfMassPosition() * wheel_mass_;
  cg /= mass_;
  s_.x = cg.x();
  s_.y = cg.y();
  s_.z = cg.z();
  s_.v = vel.dot(xc);
  s_.vy = vel.dot(yc);
  if (dt > 0.0) {
    const btVector3 acc = (vel - prev_vel_) / dt;
    s_.ax = acc.dot(xc);
    s_.ay = acc.dot(yc);
    s_.a = s_.ax;
  }
  const double yaw = std::atan2(xc.y(), xc.x());
  double d = yaw - std::remainder(yaw_unwrapped_, 2.0 * M_PI);
  d = std::remainder(d, 2.0 * M_PI);
  yaw_unwrapped_ += d;
  s_.yaw = yaw_unwrapped_;
  s_.yaw_rate = omega_c.dot(zc);
  s_.pitch = std::asin(std::clamp(-xc.z(), -1.0, 1.0));
  s_.roll = std::asin(std::clamp(yc.z(), -1.0, 1.0));
  const btQuaternion q = tc.getRotation();
  s_.orientation = {q.w(), q.x(), q.y(), q.z()};
  for (std::size_t i = 0; i < 4; ++i) {
    const CarWheel& w = w_[i];
    WheelState& ws = s_.wheels[i];
    const btTransform& tw = w.body->getWorldTransform();
    const btVector3 a_axle = axis(tw, 1);
    ws.omega = (w.body->getAngularVelocity() - omega_c).dot(a_axle);  // what a wheel-speed sensor reads
    ws.speed = radius_ * ws.omega;
    btVector3 f_dir = a_axle.cross(zc);
    f_dir.normalize();
    ws.ground_speed = w.body->getLinearVelocity().dot(f_dir);
    ws.slip = kinematic_slip(ws.ground_speed, ws.speed);
    const btVector3 hub = tw.getOrigin();
    ws.position = {hub.x(), hub.y(), hub.z()};
    const btQuaternion qc = tc.getRotation() * btQuaternion(btVector3(0, 0, 1), w.steer);
    ws.orientation = {qc.w(), qc.x(), qc.y(), qc.z()};
    ws.suspension = w.z_rel;
    // Joint drift: how far the hub has left its suspension line (the chassis z axis
    // through the hardpoint), m; an ideal joint keeps it at 0.
    {
      const btVector3 off = tw.getOrigin() - tc * w.hardpoint;
      ws.joint_drift = (off - zc * off.dot(zc)).length();
    }
    ws.steer = w.steer;
    ws.spin_angle += ws.omega * dt;
  }
}

}  // namespace

std::unique_ptr<Plant> make_bullet_car(const Scenario& sc) { return std::make_unique<BulletCar>(sc); }

// n cars in one world.
struct CarFleet::Impl {
  CarWorldContext ctx;
  std::vector<std::unique_ptr<BulletCar>> cars;
};

CarFleet::CarFleet(const Scenario& sc, int n, double spacing) : impl_(std::make_unique<Impl>()) {
  if (!sc.car()) throw std::invalid_argument("CarFleet: the scenario's vehicle.model must be car");
  for (int i = 0; i < n; ++i) impl_->cars.push_back(std::make_unique<BulletCar>(sc, &impl_->ctx, spacing * i));
}

CarFleet::~CarFleet() = default;

int CarFleet::size() const { return static_cast<int>(impl_->cars.size()); }

const PlantState& CarFleet::state(int i) const { return impl_->cars[static_cast<std::size_t>(i)]->state(); }

void CarFleet::step(std::span<const WheelActuation> act, std::span<const double> steer, double dt) {
  for (std::size_t i = 0; i < impl_->cars.size(); ++i) impl_->cars[i]->apply_forces(act.subspan(4 * i, 4), steer[i], dt);
  impl_->ctx.world.stepSimulation(dt, 0);
  for (auto& c : impl_->cars) c->after_step(dt);
}

}  // namespace tl
