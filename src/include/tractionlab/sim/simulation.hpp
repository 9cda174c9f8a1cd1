// One run of a scenario. The order of one physics tick is written once, in
// Simulation::step(): sense, driver, control (on control ticks), tire force
// element, apply, integrate (inside Plant::step), log and accumulate metrics.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "tractionlab/run/csv_writer.hpp"
#include "tractionlab/controllers/controller.hpp"
#include "tractionlab/sim/driver.hpp"
#include "tractionlab/sim/metrics.hpp"
#include "tractionlab/sim/sensors.hpp"
#include "tractionlab/plant/plant.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/brake_actuator.hpp"

namespace tl::ctrl {
class PluginController;
}

namespace tl {

struct ExpectationResult {
  Expectation bound;
  std::optional<double> value;
  bool pass = false;
};

enum class RunStatus { Ok = 0, ExpectationFailed = 1, NonFinite = 3 };

struct RunResult {
  RunStatus status = RunStatus::Ok;
  std::string message;  ///< for NonFinite: what and when
  MetricValues metrics;
  std::vector<ExpectationResult> checks;
  long steps = 0;
};

/// The controller a scenario asks for, for wheel `wheel` (0..3; 0 for the quarter car).
std::unique_ptr<ctrl::WheelController> make_controller(const Scenario& sc, int wheel = 0);

class Simulation {
 public:
  /// csv may be null (no time series). The header is written at once; the rows
  /// are written in chunks and are all in the stream once the run is done (or
  /// after finish_output(); the destructor writes what is left, so the stream
  /// must outlive the simulation).
  Simulation(const Scenario& sc, std::ostream* csv);
  bool done() const { return done_; }
  void step();
  /// Put every row so far into the stream. Called by step() when the run ends.
  void finish_output();
  /// Step until done.
  void run();
  RunResult result() const;

  double t() const { return plant_->state().t; }
  const PlantState& state() const { return plant_->state(); }
  /// The last command of wheel i.
  const ctrl::WheelCommand& command(std::size_t i = 0) const { return cmd_[i]; }
  const DriverDemand& demand() const { return demand_; }
  const Scenario& scenario() const { return sc_; }
  /// Replace wheel i's controller (a user's law: the Python bindings); returns the one
  /// it replaces. Takes effect at the next control tick; the caller resets the new one.
  std::unique_ptr<ctrl::WheelController> set_controller(std::size_t i, std::unique_ptr<ctrl::WheelController> c);
  /// The ECU's sensors and estimator (null with ideal sensing).
  const SensorChain* sensors() const { return sensors_.get(); }

 private:
  void write_header();
  void fail_non_finite(const std::string& what);
  void write_row();
  /// brakes.actuator: hydraulic: act_'s brake torques through each wheel's modulator.
  void actuate_hydraulic(double dt);

  Scenario sc_;
  std::unique_ptr<Plant> plant_;
  Driver driver_;
  std::vector<std::unique_ptr<ctrl::WheelController>> ctrl_;
  std::vector<const ctrl::PluginController*> diag_;  // per wheel: a plugin with diagnostics (CSV columns), else null
  std::ostream* csv_;
  MetricAccumulator metrics_;
  std::vector<ctrl::WheelCommand> cmd_;
  std::vector<WheelActuation> act_;
  DriverDemand demand_;
  MetricSample sample_;
  long step_ = 0;
  long n_steps_ = 0;
  long control_every_ = 1;
  long output_every_ = 1;
  long control_left_ = 0;  // steps to the next control tick (step_ % control_every_ without a division)
  long output_left_ = 0;   // steps to the next CSV row (step_ % output_every_ == 0 when it reaches 0)
  std::optional<long> end_step_;  // set at the stop
  bool done_ = false;
  bool car_ = false;
  RunStatus status_ = RunStatus::Ok;
  std::string message_;
  std::unique_ptr<CsvRowWriter> writer_;
  // The signal chain (sensors: section) and the ECU's computation delay.
  std::unique_ptr<SensorChain> sensors_;
  std::vector<ctrl::WheelCommand> computed_;  // the latest commands computed (act after delay_steps_)
  struct Pending {
    long step;  // the physics step from which they act
    std::vector<ctrl::WheelCommand> cmd;
  };
  // The commands in flight: a ring allocated once (delay / control period + 2 slots).
  std::vector<Pending> pending_;
  std::size_t pending_head_ = 0, pending_size_ = 0;
  long delay_steps_ = 0;
  std::size_t columns_ = 0;
  std::vector<HydraulicWheel> hyd_;  // brakes.actuator: hydraulic, one per wheel; empty: torque
  std::vector<double> hyd_source_;   // each inlet's source pressure on the last step, Pa
};

/// Compare metrics with the scenario's bounds.
std::vector<ExpectationResult> check_expectations(const Scenario& sc, const MetricValues& m);

}  // namespace tl
