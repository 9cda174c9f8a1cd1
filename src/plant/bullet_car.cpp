// The four-wheel car on Bullet. A chassis (sprung body: mass, full inertia,
// CG height) and four wheel rigid bodies, each joined to the chassis by a
// joint (the lean WheelJoint, car_world.hpp, or btGeneric6DofSpring2Constraint) that leaves two degrees of freedom free: the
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
#include "bullet_car.hpp"

#include "tractionlab/plant/car_fleet.hpp"

namespace tl {
namespace car_detail {


void BulletCar::apply_forces(std::span<const WheelActuation> act, double steer, double dt) {
  const btTransform& tc = chassis_->getWorldTransform();
  const btVector3 zc = axis(tc, 2);
  const btVector3 omega_c = chassis_->getAngularVelocity();
  const btVector3 vel_c = chassis_->getLinearVelocity();
  const double r = radius_;
  const double steer_c = std::clamp(steer, -car_.max_steer, car_.max_steer);
  for (std::size_t b = 0; b < 5; ++b) {
    const btRigidBody& body = b == 0 ? *chassis_ : *w_[b - 1].body;
    pose0_[b] = body.getCenterOfMassTransform();
    lin0_[b] = body.getLinearVelocity();
    ang0_[b] = body.getAngularVelocity();
  }

  // Suspension travel first: the anti-roll bars need both sides.
  btVector3 hp_world[4];  // the hardpoints in the world
  for (std::size_t i = 0; i < 4; ++i) {
    CarWheel& w = w_[i];
    const btVector3 hp = hp_world[i] = tc * w.hardpoint;
    const btVector3 hub = w.body->getCenterOfMassPosition();
    w.z_rel = (hub - hp).dot(zc);
    const btVector3 v_hp = vel_c + omega_c.cross(hp - tc.getOrigin());
    w.z_rel_rate = (w.body->getLinearVelocity() - v_hp).dot(zc);
  }
  // The chassis' share of each corner (suspension force, its moment, the brake and
  // drive reactions), summed axle by axle, left + right, so that a mirrored car gets
  // the mirrored sum bit for bit (a + b = b + a; (a + b) + c is not (a + c) + b).
  btVector3 f_corner[4], t_corner[4];
  for (std::size_t i = 0; i < 4; ++i) {
    CarWheel& w = w_[i];
    const CarWheel& other = w_[i ^ 1U];  // the same axle's other wheel
    // Steering: turn the joint frame about the chassis z axis.
    if (w.front && w.steer != steer_c) {
      w.steer = steer_c;
      w.steer_q = btQuaternion(btVector3(0, 0, 1), w.steer);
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
    const btVector3& hp = hp_world[i];
    f_corner[i] = zc * f_susp;
    t_corner[i] = (hp - tc.getOrigin()).cross(f_corner[i]);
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
    // The contact's kinematics for the force element (force_element.hpp): the slip is
    // kinematic with the effective rolling radius r (eq. 6), the patch forces act at
    // the loaded radius (their moment and the rolling resistance's about the axle).
    const double omega_abs = omega_w.dot(a_axle);  // spin about the axle (the slip sees this)
    ContactKinematics k;
    set_slip_speeds(k, hub_vel.dot(f_dir), r * omega_abs);  // the hub's speed along the heading
    k.v_y = v_patch.dot(l_dir);
    k.omega = (omega_w - omega_c).dot(a_axle);  // spin relative to the knuckle: the brake and the bearing see this
    k.fz = fz;
    const btVector3 patch_world = hub + patch_rel;
    const double mu = k.mu = road_.mu(s_.t, patch_world.x(), patch_world.y());
    k.dt = dt;
    k.mass = corner_mass_;
    k.reduced_mass = corner_reduced_mass_;
    k.lever = r_loaded;
    const AxleTire& ax = axle_[w.front ? 0 : 1];  // this wheel's tire (tire.front / tire.rear)
    const double drive = act[i].drive_torque;
    const double cap_brake = brake_actuator(w, act[i].brake_torque, dt);
    const ContactForces cf = force_element(ax.tp, ax, w.contact, k, cap_brake, drive);
    const double fx = cf.fx, fy = cf.fy, f_rr = cf.f_rr, brake = cf.brake, omega_rel = k.omega;

    // Apply at the patch: the wheel's moment -r_l F_x about the axle comes from the geometry.
    w.body->applyForce(f_dir * fx + l_dir * fy, patch_rel);
    w.body->applyCentralForce(n * fz - f_dir * cf.f_rr_vehicle);
    const double axle_torque = drive - tp_.viscous * omega_rel - r_loaded * f_rr + brake;
    w.body->applyTorque(a_axle * axle_torque);
    t_corner[i] += -a_axle * (drive - tp_.viscous * omega_rel + brake);

    WheelState& ws = s_.wheels[i];
    ws.fx = fx;
    ws.fy = fy;
    ws.fz = fz;
    ws.mu = mu;
    ws.brake_torque = brake;
    ws.rolling_resistance = f_rr;
    ws.transient_slip = w.contact.transient.slip;
    ws.slip_angle = cf.alpha;
    ws.steer = w.steer;
  }
  chassis_->applyCentralForce((f_corner[0] + f_corner[1]) + (f_corner[2] + f_corner[3]));
  chassis_->applyTorque((t_corner[0] + t_corner[1]) + (t_corner[2] + t_corner[3]));
  // Drag on the chassis, against its velocity along its heading.
  const btVector3 xc = axis(tc, 0);
  const double v_fwd = vel_c.dot(xc);
  const double f_air = tp_.air_drag * v_fwd * v_fwd * std::clamp(v_fwd / tp_.rr_speed, -1.0, 1.0);
  chassis_->applyCentralForce(-xc * f_air);
  s_.air_drag = f_air;

  prev_vel_ = chassis_->getLinearVelocity();
}

void BulletCar::hold_if_at_rest(double dt) {
  // Every material point's speed within the band, after the step and in its change over
  // it: each body's velocity, and its angular velocity at the body's largest radius (the
  // wheel's r; the chassis' its farthest hardpoint). What the rolling resistance holds
  // (Coulomb) is the motion along the road: the bodies' velocities in the road plane and
  // the wheels' spin. The rest (along the road normal, the chassis' rotations, the
  // wheels' other rotations) has no friction at rest, only springs: it must have died
  // down to a speed amplitude within the band at the slowest of them, the suspension's
  // omega_s = sqrt(k / m_corner).
  const double band = standstill_speed(tp_, dt);
  double lever_c = 0.0, wn = 1e300;
  for (const CarWheel& w : w_) {
    lever_c = std::max(lever_c, static_cast<double>(w.hardpoint.length()));
    wn = std::min(wn, std::sqrt(w.susp->stiffness * tp_.gravity / std::max(w.static_load, 1e-9)));
  }
  const double wn_dt = wn * dt;
  const btVector3& n = road_shape_->getPlaneNormal();
  auto split = [&](const btVector3& v, double& normal) {  // v = n normal + in-plane
    normal = v.dot(n);
    return v - n * normal;
  };
  for (std::size_t b = 0; b < 5; ++b) {
    const btRigidBody& body = b == 0 ? *chassis_ : *w_[b - 1].body;
    double vn = 0.0, vn0 = 0.0;
    const btVector3 vt = split(body.getLinearVelocity(), vn), vt0 = split(lin0_[b], vn0);
    if (!within_standstill_spring(vn, vn0, band, wn_dt)) return;
    for (int c = 0; c < 3; ++c)
      if (!within_standstill(vt[c], vt0[c], band)) return;
    const btVector3 om = body.getAngularVelocity();
    if (b == 0) {
      for (int c = 0; c < 3; ++c)
        if (!within_standstill_spring(lever_c * om[c], lever_c * ang0_[b][c], band, wn_dt)) return;
    } else {
      const btVector3 a = axis(body.getWorldTransform(), 1);  // the axle
      const double spin = om.dot(a), spin0 = ang0_[b].dot(a);
      if (!within_standstill(radius_ * spin, radius_ * spin0, band)) return;
      const btVector3 rest = om - a * spin, rest0 = ang0_[b] - a * spin0;
      for (int c = 0; c < 3; ++c)
        if (!within_standstill_spring(radius_ * rest[c], radius_ * rest0[c], band, wn_dt)) return;
    }
  }
  for (std::size_t b = 0; b < 5; ++b) {
    btRigidBody& body = b == 0 ? *chassis_ : *w_[b - 1].body;
    body.setLinearVelocity(btVector3(0, 0, 0));
    body.setAngularVelocity(btVector3(0, 0, 0));
    body.setCenterOfMassTransform(pose0_[b]);  // also the interpolation transform and velocities
  }
}

void BulletCar::read_state(double dt) {
  const btTransform& tc = chassis_->getWorldTransform();
  const btVector3 xc = axis(tc, 0), yc = axis(tc, 1), zc = axis(tc, 2);
  const btVector3 vel = chassis_->getLinearVelocity();
  const btVector3 omega_c = chassis_->getAngularVelocity();
  // Whole-car CG position from the bodies.
  btVector3 cg = chassis_->getCenterOfMassPosition() * chassis_->getMass();
  // Left + right first, axle by axle: a mirrored car has the mirrored CG bit for bit.
  cg += ((w_[0].body->getCenterOfMassPosition() + w_[1].body->getCenterOfMassPosition()) +
         (w_[2].body->getCenterOfMassPosition() + w_[3].body->getCenterOfMassPosition())) * wheel_mass_;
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
  const btQuaternion q = tc.getRotation();  // once: the wheels' frames below turn it by their steer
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
    const btQuaternion qc = q * w.steer_q;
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

}  // namespace car_detail

using car_detail::BulletCar;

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
