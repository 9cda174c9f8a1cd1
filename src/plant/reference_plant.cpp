// The reference plant: the paper's eqs. (1)-(2) integrated directly with
// semi-implicit Euler (velocities first, then positions with the new
// velocities: the same scheme Bullet uses, so the two plants differ only in
// what Bullet adds: the joint, the vertical tire spring, the contact search).
#include <cmath>

#include "plants.hpp"

namespace tl {

ReferenceQuarterCar::ReferenceQuarterCar(const Scenario& sc) : p_(quarter_car_params(sc)), road_(sc.road) {
  s_.wheels.resize(1);
  s_.v = sc.initial_speed;
  s_.wheels[0].omega = sc.initial_speed / p_.radius;
  s_.wheels[0].speed = sc.initial_speed;
  s_.wheels[0].ground_speed = sc.initial_speed;
  s_.wheels[0].fz = p_.mass * p_.gravity;
  s_.wheels[0].mu = road_.mu(0.0, 0.0);
  s_.z = p_.radius;
  s_.wheels[0].position = {0.0, 0.0, p_.radius};
}

void ReferenceQuarterCar::step(std::span<const WheelActuation> acts, double /*steer*/, double dt) {
  const WheelActuation& act = acts[0];
  const double fz = p_.mass * p_.gravity;  // one wheel carries M: F_z = M g
  const double mu = road_.mu(s_.t, s_.x);
  const ContactForces f = force_element(p_, ts_, s_.v, s_.wheels[0].omega, fz, mu, act.brake_torque, act.drive_torque, dt);
  double a = (f.fx - f.f_rr_vehicle - f.f_air) / p_.mass;                        // eq. (2)
  const double v0 = s_.v, w0 = s_.wheels[0].omega;
  double v1 = v0 + a * dt;
  double w1 = w0 + dt * (f.torque_other + f.brake) / p_.inertia;                 // eq. (1)
  // Standstill (force_element.hpp): both speeds within the band, the car is at rest.
  const double band = standstill_speed(p_, dt);
  if (within_standstill(v1, v0, band) && within_standstill(p_.radius * w1, p_.radius * w0, band)) {
    v1 = 0.0;
    w1 = 0.0;
    a = -v0 / dt;
  }
  s_.v = v1;
  s_.x += s_.v * dt;
  s_.wheels[0].omega = w1;
  s_.wheels[0].spin_angle += s_.wheels[0].omega * dt;
  s_.t += dt;
  s_.a = a;
  s_.air_drag = f.f_air;
  auto& w = s_.wheels[0];
  w.speed = p_.radius * w.omega;
  w.ground_speed = s_.v;
  w.slip = kinematic_slip(s_.v, w.speed);
  w.transient_slip = ts_.transient.slip;
  w.fx = f.fx;
  w.fz = fz;
  w.mu = mu;
  w.brake_torque = f.brake;
  w.rolling_resistance = f.f_rr;
  w.position = {s_.x, 0.0, p_.radius};
}

}  // namespace tl
