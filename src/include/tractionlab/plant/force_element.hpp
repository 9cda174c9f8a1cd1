// The tire force element of every plant: the quarter car (sim.plant: bullet,
// bullet_hinge, reference) and each wheel of the car call the same code, so the
// contact physics is written once (docs/model.md, "The tire force element").
//
// The plant measures the contact (ContactKinematics: the hub's speed along the wheel
// heading, the patch's lateral velocity, the slip speed and V* of eq. (6), F_z, mu,
// the step, the masses the slip speeds move, the moment arm of the patch force) and
// applies what the element returns (ContactForces) to its bodies. The element holds,
// for every tire model (eq. (9) B C D E, Pacejka '89, a mu-slip table, a .tir MF 6.1
// file):
//   - the transient slips (tire/transient.hpp): longitudinal, with its adhesion limit
//     and sliding patch; for the car also the lateral one (sigma_y ds_y/dt + V* s_y =
//     -v_y, s_y ~ tan(alpha)) with its own adhesion limit,
//   - the steady force: the pure longitudinal curve, or for the car the combined-slip
//     forces (tire/combined.hpp, or MF 6.1's own combined slip),
//   - the low-speed damping of each channel (implicit, capped by friction),
//   - the rolling resistance F_rr = (c1 + c2 v^2) F_z sgn(v) (eqs. 4-5) and its moment
//     at the lever arm, the viscous wheel friction, and the friction brake with its hold.
#pragma once

#include <algorithm>
#include <cmath>

#include "tractionlab/plant/quarter_car.hpp"
#include "tractionlab/tire/combined.hpp"
#include "tractionlab/tire/lateral.hpp"

namespace tl {

/// One wheel's contact over one tick: what the force element reads. ISO 8855 axes of the
/// wheel on the road (x along the wheel heading, y to the left).
struct ContactKinematics {
  double v = 0.0;             ///< hub speed along the wheel heading, m/s, forward positive
  double v_y = 0.0;           ///< lateral velocity of the contact patch, m/s, left positive (car only)
  double v_s = 0.0;           ///< slip speed v - r omega_spin, m/s (r the effective rolling radius; eq. 6)
  double v_ref = 0.0;         ///< V* = max(|v|, |r omega_spin|), m/s
  double omega = 0.0;         ///< wheel spin relative to the knuckle (brake, viscous friction), rad/s, about +y
  double fz = 0.0;            ///< normal load, N (>= 0)
  double mu = 0.0;            ///< road friction at the patch, 1
  double dt = 0.0;            ///< step, s
  double mass = 0.0;          ///< translating mass on this wheel (M quarter car, M/4 car), kg: moved by v_y, and by v_s while the brake holds the wheel
  double reduced_mass = 0.0;  ///< 1 / (1/mass + r^2/I), kg: moved by v_s while the wheel turns
  double lever = 0.0;         ///< radius the patch forces act at (moment arm about the axle), m
};

/// v, v_s and v_ref of eq. (6) from the hub speed v (m/s) and the rolling speed r omega (m/s).
inline void set_slip_speeds(ContactKinematics& k, double v, double wheel_speed) {
  k.v = v;
  k.v_s = v - wheel_speed;
  k.v_ref = std::max(std::abs(v), std::abs(wheel_speed));
}

/// The car's lateral channel of a tire.
struct LateralChannel {
  tire::LateralParams lat;
  tire::CombinedParams comb;
  tire::CombinedPeaks peaks{};  ///< peak slips of the longitudinal curve and `lat` (tire/combined.hpp)
  double c_lat = 0.0;           ///< lateral low-speed damping c0_y, N s/m
  double sigma_y = 0.3;         ///< lateral relaxation length, m
};

/// The element's output for one tick.
struct ContactForces {
  double fx = 0.0;            ///< tire force on the wheel at the patch, along the heading, forward positive, N
  double fy = 0.0;            ///< lateral tire force at the patch, left positive, N (car only)
  double alpha = 0.0;         ///< slip angle of the force, atan(s_y), rad (lateral.hpp's sign; car only)
  double f_rr = 0.0;          ///< rolling resistance eta F_z, N, positive opposing forward motion
  double f_rr_vehicle = 0.0;  ///< the part of it acting on the vehicle directly (eq. 2), N
  double f_air = 0.0;         ///< N, positive opposing forward motion (quarter car; the car's is on its chassis)
  double torque_other = 0.0;  ///< wheel torque about +y except the brake: T_drive - f_w w - l F_rr - l F_x, N m
  double brake = 0.0;         ///< brake torque about +y, N m (opposes rotation; never reverses it)
};

/// The force element's memory between ticks.
struct ContactState {
  tire::TransientState transient{};
  double lat_slip = 0.0;    ///< lateral transient slip s_y ~ tan(alpha'), 1 (car only)
  bool wheel_held = false;  ///< the brake held the wheel at rest over the last tick
  /// The .tir tire's load terms of the last longitudinal evaluation (the quarter car's
  /// element: F_z seldom changes; reused only for the same bits, so the same doubles).
  tire::MfLoadMemo mf_memo{};
};

/// The element without a lateral channel (the quarter car): advances the transient slip,
/// evaluates the longitudinal force, the rolling resistance and the brake.
ContactForces force_element(const QuarterCarParams& p, ContactState& cs, const ContactKinematics& k,
                            double brake_capacity, double drive_torque);

/// The same with the lateral channel `lc` (a car's wheel): combined-slip forces.
ContactForces force_element(const QuarterCarParams& p, const LateralChannel& lc, ContactState& cs,
                            const ContactKinematics& k, double brake_capacity, double drive_torque);

/// The quarter car's call: the hub speed v (m/s) and wheel rate omega (rad/s), mass M,
/// lever and rolling radius r; also the air drag c_air v^2 sgn(v) (eq. 3).
ContactForces force_element(const QuarterCarParams& p, ContactState& cs, double v, double omega, double fz,
                            double mu, double brake_capacity, double drive_torque, double dt);

/// The standstill band of a plant (docs/model.md, "Standstill"), m/s: v_stop = c1 g dt,
/// the speed that one step of the full (Coulomb) rolling resistance c1 F_z takes from the
/// mass that carries F_z. A plant whose every speed ends a step within v_stop of zero and
/// changed by at most v_stop over it (so the net force on it is within c1 F_z, what the
/// rolling resistance holds at rest) is at rest: the plant sets its speeds to exactly 0 and
/// leaves its positions where they were at the start of the step. 0 (no band) if c1 = 0.
inline double standstill_speed(const QuarterCarParams& p, double dt) { return p.c1 * p.gravity * dt; }

/// One speed's part of the standstill test: the speed after the step (m/s) and before it.
/// For a speed the rolling resistance holds (the rolling direction: Coulomb friction at rest).
inline bool within_standstill(double after, double before, double band) {
  return std::abs(after) <= band && std::abs(after - before) <= band;
}

/// The same for a mode with no friction at rest, a damped spring of natural frequency
/// omega_n (the suspension, the tire's vertical spring): at rest only once its speed
/// amplitude sqrt(v^2 + (a / omega_n)^2) is within sqrt(2) band, so that a turning point of
/// a rock is not taken for rest: |v| <= band and |dv| <= omega_n dt band.
inline bool within_standstill_spring(double after, double before, double band, double omega_n_dt) {
  return std::abs(after) <= band && std::abs(after - before) <= omega_n_dt * band;
}

/// Coulomb friction brake of capacity `capacity` (N m >= 0) on a wheel of
/// inertia I (kg m^2) spinning at omega (rad/s) with the other torques
/// torque_other (N m) over dt (s): the torque that stops the wheel exactly this
/// step if the brake can hold it, else the full capacity against the rotation.
/// It never drives the wheel backwards.
double brake_friction_torque(double omega, double torque_other, double inertia, double capacity, double dt);

}  // namespace tl
