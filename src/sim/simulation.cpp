#include "tractionlab/sim/simulation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "tractionlab/plant/quarter_car.hpp"
#include "tractionlab/controllers/plugin.hpp"
#include "tractionlab/scenario/registry.hpp"

namespace tl {
namespace {

long steps_per(double period, double dt) { return std::max(1L, std::lround(period / dt)); }

// Whether every argument is finite, with one test: x - x is +0 for every finite double
// and NaN for an infinity or a NaN, and a sum with a NaN in it is NaN.
template <class... T>
bool all_finite(T... x) {
  return ((x - x) + ...) == 0.0;
}

const char* const kWheelColumns[] = {"omega", "speed", "slip", "slip_ref", "torque", "brake_demand", "fx", "fz",
                                     "mu", "mu_est", "brake_torque", "drive_torque", "control", "active",
                                     "transient_slip"};
const char* const kCarWheelColumns[] = {"fy", "slip_angle", "steer"};
// brakes.actuator: hydraulic only, after every other column (docs/brakes.md).
const char* const kHydraulicWheelColumns[] = {"pressure", "valve", "pressure_source", "accumulator_volume"};

}  // namespace

const ControllerSpec& controller_spec(const Scenario& sc, int wheel) {
  return (sc.car() && wheel >= 2) ? sc.controller_rear : sc.controller;
}

std::unique_ptr<ctrl::WheelController> make_controller(const Scenario& sc, int wheel) {
  const ControllerSpec& cs = controller_spec(sc, wheel);
  return controller_row(cs.type).make(sc, cs, wheel);
}

Simulation::Simulation(const Scenario& sc, std::ostream* csv)
    : sc_(sc),
      plant_(make_plant(sc_)),
      driver_(sc_),
      csv_(csv),
      metrics_(sc.sim.stop_speed, sc.metrics.slip_band, sc.metrics.settle_time,
               static_cast<int>(plant_->state().wheels.size()), sc.metrics.window_from, sc.metrics.window_to,
               sc.metrics.rest_settle) {
  const std::size_t n = plant_->state().wheels.size();
  car_ = n > 1;
  for (std::size_t i = 0; i < n; ++i) ctrl_.push_back(make_controller(sc_, static_cast<int>(i)));
  // A plugin's named diagnostics: extra CSV columns, only where one declares some.
  for (std::size_t i = 0; i < n; ++i) {
    const auto* p = dynamic_cast<const ctrl::PluginController*>(ctrl_[i].get());
    diag_.push_back(p && !p->diagnostic_names().empty() ? p : nullptr);
  }
  cmd_.resize(n);
  act_.resize(n);
  sample_.wheels.resize(n);
  n_steps_ = std::lround(sc.sim.duration / sc.sim.dt);
  control_every_ = steps_per(1.0 / sc.controller.rate, sc.sim.dt);
  output_every_ = sc.sim.output_rate ? steps_per(1.0 / *sc.sim.output_rate, sc.sim.dt) : 1;
  output_left_ = output_every_;
  if (sc.brakes.actuator == BrakeActuator::Hydraulic) {
    // Brake gain K = T_full / max_pressure: the driver's full demand is full master-cylinder pressure.
    const CarSpec& car = sc.vehicle.car;
    for (std::size_t i = 0; i < n; ++i) {
      const double full = car_ ? (i < 2 ? car.brake_max_front : car.brake_max_rear) : sc.vehicle.max_brake_torque;
      hyd_.emplace_back(sc.brakes.hydraulic, full / sc.brakes.hydraulic.max_pressure, sc.sim.dt);
    }
    hyd_source_.assign(n, 0.0);
  }
  demand_ = driver_.demand(0.0, plant_->state(), sc.sim.dt);
  for (std::size_t i = 0; i < n; ++i) {
    cmd_[i].brake_torque = demand_.wheels[i].brake;
    cmd_[i].drive_torque = demand_.wheels[i].drive;
  }
  computed_ = cmd_;
  delay_steps_ = std::lround(sc.controller.delay / sc.sim.dt);
  // At most delay / control period + 1 commands wait at a tick (one more while the oldest acts).
  if (delay_steps_ > 0)
    pending_.assign(static_cast<std::size_t>(delay_steps_ / control_every_ + 2), Pending{0, cmd_});
  if (sc.sensors.enabled)
    sensors_ = std::make_unique<SensorChain>(sc.sensors, plant_->state(), sc.vehicle.wheel_radius, sc.sim.dt, car_);
  if (csv_) {
    write_header();
    writer_ = std::make_unique<CsvRowWriter>(*csv_, columns_);
    write_row();
  }
}

std::unique_ptr<ctrl::WheelController> Simulation::set_controller(std::size_t i, std::unique_ptr<ctrl::WheelController> c) {
  ctrl_.at(i).swap(c);
  return c;
}

void Simulation::write_header() {
  std::string h = "t,x,v";
  const std::size_t n = plant_->state().wheels.size();
  for (std::size_t i = 0; i < n; ++i)
    for (const char* c : kWheelColumns) h += ",w" + std::to_string(i) + "_" + c;
  h += ",a";
  if (car_) {
    h += ",y,yaw,yaw_rate,ax,ay,steer,z,pitch,roll";
    for (std::size_t i = 0; i < n; ++i)
      for (const char* c : kCarWheelColumns) h += ",w" + std::to_string(i) + "_" + c;
  }
  if (sensors_) {
    // The ECU's view (docs/sensors.md): only with a sensors: section.
    h += ",v_ref,ax_sensed";
    if (car_) h += ",ay_sensed,yaw_rate_sensed";
    for (std::size_t i = 0; i < n; ++i) h += ",w" + std::to_string(i) + "_speed_sensed,w" + std::to_string(i) + "_slip_sensed";
  }
  for (std::size_t i = 0; i < hyd_.size(); ++i)
    for (const char* c : kHydraulicWheelColumns) h += ",w" + std::to_string(i) + "_" + c;
  for (std::size_t i = 0; i < n; ++i)
    if (diag_[i])
      for (const auto& d : diag_[i]->diagnostic_names()) h += ",w" + std::to_string(i) + "_plugin_" + d;
  *csv_ << h << '\n';
  columns_ = static_cast<std::size_t>(std::count(h.begin(), h.end(), ',')) + 1;
}

void Simulation::finish_output() {
  if (writer_) writer_->finish();
}

void Simulation::write_row() {
  const PlantState& s = plant_->state();
  double* row = writer_->row();
  std::size_t k = 0;
  auto col = [&](double v) { row[k++] = v; };
  col(s.t);
  col(s.x);
  col(s.v);
  for (std::size_t i = 0; i < s.wheels.size(); ++i) {
    const WheelState& w = s.wheels[i];
    const ctrl::WheelCommand& c = cmd_[i];
    col(w.omega);
    col(w.speed);
    col(w.slip);
    col(c.slip_ref);
    col(act_[i].drive_torque + w.brake_torque);
    col(demand_.wheels[i].brake);
    col(w.fx);
    col(w.fz);
    col(w.mu);
    col(c.mu_est);
    col(c.brake_torque);
    col(c.drive_torque);
    col(c.control);
    col(c.phase == ctrl::Phase::Inactive ? 0.0 : 1.0);
    col(w.transient_slip);
  }
  col(s.a);
  if (car_) {
    col(s.y);
    col(s.yaw);
    col(s.yaw_rate);
    col(s.ax);
    col(s.ay);
    col(demand_.steer);
    col(s.z);
    col(s.pitch);
    col(s.roll);
    for (const WheelState& w : s.wheels) {
      col(w.fy);
      col(w.slip_angle);
      col(w.steer);
    }
  }
  if (sensors_) {
    const SensorChain& se = *sensors_;
    col(se.v_ref());
    col(se.ax());
    if (car_) {
      col(se.ay());
      col(se.yaw_rate());
    }
    for (std::size_t i = 0; i < s.wheels.size(); ++i) {
      col(se.wheel_speed(i));
      col(kinematic_slip(se.v_ref(), se.wheel_speed(i)));
    }
  }
  for (std::size_t i = 0; i < hyd_.size(); ++i) {
    col(hyd_[i].pressure());
    col(static_cast<double>(static_cast<int>(hyd_[i].valve())));
    col(hyd_source_[i]);
    col(hyd_[i].accumulator_volume());
  }
  for (const ctrl::PluginController* p : diag_)
    if (p)
      for (std::size_t j = 0; j < p->diagnostic_names().size(); ++j) col(p->diagnostics()[j]);
  assert(k == columns_);
  writer_->commit();
}

void Simulation::step() {
  if (done_) return;
  const double dt = sc_.sim.dt;
  const PlantState& s = plant_->state();
  const double t = s.t;
  const std::size_t n = s.wheels.size();
  // Driver, then sense and control (every control tick; the command holds in between).
  driver_.demand(t, s, dt, demand_);
  if (control_left_ == 0) control_left_ = control_every_;
  if (control_left_-- == control_every_) {  // step_ % control_every_ == 0
    const double dt_control = dt * static_cast<double>(control_every_);
    if (sensors_) {
      // The ECU's own state and the brake-light switch say whether the wheels may be slipping.
      bool braking = demand_.braking, traction = false, regulating = false;
      for (const ctrl::WheelCommand& c : delay_steps_ == 0 ? cmd_ : computed_) {
        braking = braking || c.phase == ctrl::Phase::Braking;
        traction = traction || c.phase == ctrl::Phase::Traction;
        regulating = regulating || c.phase != ctrl::Phase::Inactive;
      }
      sensors_->control_tick(braking, traction, dt_control, regulating);
    }
    std::vector<ctrl::WheelCommand>& out = delay_steps_ == 0 ? cmd_ : computed_;
    for (std::size_t i = 0; i < n; ++i) {
      ctrl::WheelMeasurement m;
      m.t = t;
      m.v = s.wheels[i].ground_speed;
      m.wheel_speed = s.wheels[i].speed;
      m.brake_demand = demand_.wheels[i].brake;
      m.drive_demand = demand_.wheels[i].drive;
      m.wheel = static_cast<int>(i);
      if (sensors_) {
        m.v = sensors_->v_ref();
        m.wheel_speed = sensors_->wheel_speed(i);
        m.v_estimated = true;
        m.ax = sensors_->ax();
        m.ay = sensors_->ay();
        m.yaw_rate = sensors_->yaw_rate();
      }
      if (!hyd_.empty()) m.brake_pressure = hyd_[i].pressure();
      out[i] = ctrl_[i]->update(m, dt_control);
    }
    if (delay_steps_ > 0) {
      assert(pending_size_ < pending_.size());
      Pending& p = pending_[(pending_head_ + pending_size_) % pending_.size()];
      p.step = step_ + delay_steps_;
      p.cmd = computed_;  // the same size: no allocation
      ++pending_size_;
    }
  }
  // ECU delay: a command acts delay_steps_ after its tick and holds until the next one acts.
  while (pending_size_ > 0 && pending_[pending_head_].step <= step_) {
    cmd_ = pending_[pending_head_].cmd;
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_size_;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const ctrl::WheelCommand& c = cmd_[i];
    if (!all_finite(c.brake_torque, c.drive_torque, c.control, c.mu_est)) {
      const char* what = !std::isfinite(c.brake_torque) ? "brake torque" : !std::isfinite(c.drive_torque) ? "drive torque"
                         : !std::isfinite(c.control)    ? "control signal" : "mu estimate";
      fail_non_finite("the controller's " + std::string(what) + " of wheel " + std::to_string(i) + " became non-finite at t = " +
                      std::to_string(t) + " s");
      return;
    }
    // A brake presses, it never drives: the command is held to [0, T_max] whatever the law says.
    act_[i] = WheelActuation{std::clamp(c.brake_torque, 0.0, sc_.vehicle.max_brake_torque), c.drive_torque};
  }
  if (car_) {
    // TCS on the car's driven wheels. Through the brake (default): the open
    // differential keeps splitting the engine torque equally, and the law's cut
    // of a wheel's torque is applied by that wheel's brake. Through the engine:
    // both wheels of an axle get the smaller of the two commands.
    for (std::size_t axle = 0; axle < 2; ++axle) {
      const ControllerSpec& cs = controller_spec(sc_, static_cast<int>(2 * axle));
      for (std::size_t k = 2 * axle; k < 2 * axle + 2; ++k) {
        if (cmd_[k].phase != ctrl::Phase::Traction) continue;
        if (cs.tcs_actuator == TcsActuator::Brake) {
          act_[k].brake_torque =
              std::min(sc_.vehicle.max_brake_torque, cmd_[k].brake_torque + (demand_.wheels[k].drive - cmd_[k].drive_torque));
          act_[k].drive_torque = demand_.wheels[k].drive;
        }
      }
      if (cs.tcs_actuator == TcsActuator::Engine) {
        const double d = std::min(act_[2 * axle].drive_torque, act_[2 * axle + 1].drive_torque);
        act_[2 * axle].drive_torque = act_[2 * axle + 1].drive_torque = d;
      }
    }
  }
  if (!hyd_.empty()) actuate_hydraulic(dt);
  // Tire force element, apply, integrate.
  plant_->step(act_, demand_.steer, dt);
  ++step_;

  const PlantState& ns = plant_->state();
  bool finite = all_finite(ns.x, ns.y, ns.v, ns.yaw);
  for (const WheelState& w : ns.wheels) finite = finite && all_finite(w.omega, w.fx, w.fz);
  if (!finite) {
    fail_non_finite("the state became non-finite at t = " + std::to_string(ns.t) + " s (position, speed, wheel spin or tire force)");
    return;
  }
  sample_.t = ns.t;
  sample_.dt = dt;
  sample_.x = ns.x;
  sample_.y = ns.y;
  // The car's speed over ground (it may slide sideways, a spun car has v ~ 0 along its heading).
  sample_.v = car_ ? std::hypot(ns.v, ns.vy) : ns.v;
  sample_.yaw = ns.yaw;
  sample_.yaw_rate = ns.yaw_rate;
  sample_.braking = demand_.braking;
  sample_.path_error = driver_.path_error(ns);
  if (sensors_) {
    sensors_->sample(ns);
    sample_.has_v_ref = true;
    sample_.v_ref = sensors_->v_ref();
    sample_.v_forward = ns.v;
  }
  for (std::size_t i = 0; i < n; ++i) {
    WheelSample& w = sample_.wheels[i];
    w.wheel_speed = ns.wheels[i].speed;
    w.slip = ns.wheels[i].slip;
    w.slip_ref = cmd_[i].slip_ref;
    w.active = cmd_[i].phase != ctrl::Phase::Inactive;
    w.fx = ns.wheels[i].fx;
    w.mu_est = cmd_[i].mu_est;
    w.joint_drift = ns.wheels[i].joint_drift;
    w.hub_x = ns.wheels[i].position[0];
    w.hub_y = ns.wheels[i].position[1];
  }
  const bool was_stopped = metrics_.stopped();
  metrics_.add(sample_);
  if (!was_stopped && metrics_.stopped()) end_step_ = step_ + std::lround(sc_.sim.run_after_stop / dt);

  const bool last = step_ >= n_steps_ || (end_step_ && step_ >= *end_step_);
  const bool output_tick = --output_left_ == 0;  // step_ % output_every_ == 0
  if (output_tick) output_left_ = output_every_;
  if (csv_ && (output_tick || last)) write_row();
  if (last) {
    done_ = true;
    finish_output();
  }
}

void Simulation::actuate_hydraulic(double dt) {
  // The brake torques asked above (act_) become pressure requests of each wheel's
  // modulator, or the controller sets the valves itself (docs/brakes.md, "Commands").
  const HydraulicSpec& h = sc_.brakes.hydraulic;
  for (std::size_t i = 0; i < hyd_.size(); ++i) {
    HydraulicWheel& w = hyd_[i];
    const ctrl::WheelCommand& c = cmd_[i];
    const double k = w.gain();  // N m/Pa
    // The master cylinder: the driver's demand over the gain (at most max_pressure).
    double ps = k > 0.0 ? std::min(demand_.wheels[i].brake / k, h.max_pressure) : 0.0;
    if (c.phase == ctrl::Phase::Traction) ps = std::max(ps, h.pump_pressure);  // TCS: the pump builds
    else if (h.active_build && c.phase == ctrl::Phase::Braking && c.valve == ctrl::Valve::Torque && k > 0.0 &&
             act_[i].brake_torque / k > ps)
      ps = std::max(ps, h.pump_pressure);  // active build: the law asks more than the driver's pressure
    if (c.phase == ctrl::Phase::Inactive) {
      w.command(ValveState::Build);  // valves at rest: inlet open, outlet closed
    } else {
      switch (c.valve) {
        case ctrl::Valve::Build: w.command(ValveState::Build); break;
        case ctrl::Valve::Hold: w.command(ValveState::Hold); break;
        case ctrl::Valve::Dump: w.command(ValveState::Dump); break;
        case ctrl::Valve::Torque: w.track(k > 0.0 ? act_[i].brake_torque / k : 0.0, ps, dt); break;
      }
    }
    w.step(ps, dt);
    hyd_source_[i] = ps;
    act_[i].brake_torque = std::min(w.torque(), sc_.vehicle.max_brake_torque);
  }
}

void Simulation::fail_non_finite(const std::string& what) {
  status_ = RunStatus::NonFinite;
  message_ = what;
  done_ = true;
  finish_output();
}

void Simulation::run() {
  while (!done_) step();
}

std::vector<ExpectationResult> check_expectations(const Scenario& sc, const MetricValues& m) {
  std::vector<ExpectationResult> out;
  for (const auto& e : sc.expect) {
    ExpectationResult r;
    r.bound = e;
    auto it = m.find(e.metric);
    if (it != m.end()) r.value = it->second;
    r.pass = r.value.has_value() && (!e.min || *r.value >= *e.min) && (!e.max || *r.value <= *e.max);
    out.push_back(r);
  }
  return out;
}

RunResult Simulation::result() const {
  RunResult r;
  r.steps = step_;
  r.metrics = metrics_.values();
  if (sc_.controller.type == ControllerType::None && sc_.controller_rear.type == ControllerType::None) r.metrics["mu_est_final"] = std::nullopt;
  r.checks = check_expectations(sc_, r.metrics);
  r.status = status_;
  r.message = message_;
  if (r.status == RunStatus::Ok)
    for (const auto& c : r.checks)
      if (!c.pass) r.status = RunStatus::ExpectationFailed;
  return r;
}

}  // namespace tl
