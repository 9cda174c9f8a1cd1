// tractionlab._core: the Python bindings (pybind11). The pure-Python package
// src/python/tractionlab/ wraps this module; docs/python.md is the API.
//
// Everything here calls the library the CLI calls: the loader (load_scenario, the
// same messages), Simulation (the same loop), DirRun/complete_result (a run's folder),
// summary_json (summary.json's text), and for compare and sweep the CLI's own
// command functions (src/cli/run_commands.cpp, sweep_command.cpp), so that their
// folders are the CLI's byte for byte.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "tractionlab/controllers/controller.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/run/dir_run.hpp"
#include "tractionlab/run/summary.hpp"
#include "tractionlab/scenario/registry.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/simulation.hpp"
#include "tractionlab/study/execute_run.hpp"

namespace py = pybind11;

// run_commands.cpp prints the usage after a malformed command line; the bindings
// build every command line themselves, so this text is only a pointer.
std::string tl::cli::usage() { return "usage: see `tractionlab --help`\n"; }

namespace {

using tl::ctrl::WheelCommand;
using tl::ctrl::WheelController;
using tl::ctrl::WheelMeasurement;

/// A scenario as loaded: what the loader returned, and what it was loaded from
/// (compare and sweep run the CLI's commands on the file with the same --set).
struct LoadedScenario {
  tl::Scenario sc;
  std::vector<tl::Override> overrides;
  bool from_file = false;
};

/// What a controller sees in Python: WheelMeasurement and the time since the
/// previous control tick.
struct Measurement : WheelMeasurement {
  double dt = 0.0;  ///< s, the control period (1 / controller.rate, whole physics steps)
};

/// The last measurement a wheel's controller was given.
struct Tap {
  Measurement m;
  bool seen = false;
};

/// A built-in controller that records what it is given (for Simulation.measurement()).
class Recording final : public WheelController {
 public:
  Recording(std::unique_ptr<WheelController> inner, Tap* tap) : inner_(std::move(inner)), tap_(tap) {}
  void reset() override { inner_->reset(); }
  WheelCommand update(const WheelMeasurement& m, double dt) override {
    static_cast<WheelMeasurement&>(tap_->m) = m;
    tap_->m.dt = dt;
    tap_->seen = true;
    return inner_->update(m, dt);
  }

 private:
  std::unique_ptr<WheelController> inner_;
  Tap* tap_;
};

double number_field(const py::dict& d, const char* key, double def) {
  return d.contains(key) ? py::cast<double>(d[key]) : def;
}

/// A controller's return value as a command: a Command, a number (the brake torque,
/// N m; the driver's drive demand passes; phase inactive, as the pass-through's), or a
/// dict of Command's fields.
WheelCommand to_command(const py::handle& r, const WheelMeasurement& m) {
  if (py::isinstance<WheelCommand>(r)) return py::cast<WheelCommand>(r);
  if (py::isinstance<py::dict>(r)) {
    const auto d = py::reinterpret_borrow<py::dict>(r);
    for (const auto& kv : d) {
      const auto k = py::cast<std::string>(kv.first);
      if (k != "brake_torque" && k != "drive_torque" && k != "phase" && k != "slip_ref" && k != "mu_est" && k != "control" &&
          k != "valve")
        throw py::value_error("the controller's command has an unknown key '" + k +
                              "' (expected brake_torque, drive_torque, phase, slip_ref, mu_est, control, valve)");
    }
    WheelCommand c;
    c.brake_torque = number_field(d, "brake_torque", 0.0);
    c.drive_torque = number_field(d, "drive_torque", m.drive_demand);
    c.slip_ref = number_field(d, "slip_ref", 0.0);
    c.mu_est = number_field(d, "mu_est", 0.0);
    c.control = number_field(d, "control", 0.0);
    if (d.contains("phase")) c.phase = py::cast<tl::ctrl::Phase>(d["phase"]);
    if (d.contains("valve")) c.valve = py::cast<tl::ctrl::Valve>(d["valve"]);
    return c;
  }
  if (PyFloat_Check(r.ptr()) || PyLong_Check(r.ptr()) || PyNumber_Check(r.ptr())) {  // numpy scalars too
    WheelCommand c;
    c.brake_torque = py::cast<double>(r);
    c.drive_torque = m.drive_demand;
    return c;
  }
  throw py::type_error("the controller returned " + py::cast<std::string>(py::str(r.get_type().attr("__name__"))) +
                       " (expected a tractionlab.Command, a number: the brake torque in N m, or a dict of Command's fields)");
}

/// A Python controller: an object with update(measurement) (and reset()), or a callable.
class PyController final : public WheelController {
 public:
  PyController(py::object obj, Tap* tap) : obj_(std::move(obj)), tap_(tap) {
    update_ = py::hasattr(obj_, "update") ? obj_.attr("update") : obj_;
    if (!PyCallable_Check(update_.ptr()))
      throw py::type_error("a controller is a callable or an object with update(measurement) (and reset())");
  }
  void reset() override {
    if (py::hasattr(obj_, "reset")) obj_.attr("reset")();
  }
  WheelCommand update(const WheelMeasurement& m, double dt) override {
    static_cast<WheelMeasurement&>(tap_->m) = m;
    tap_->m.dt = dt;
    tap_->seen = true;
    const py::object r = update_(tap_->m);
    return to_command(r, m);
  }

 private:
  py::object obj_, update_;
  Tap* tap_;
};

/// The time series text (header, rows) as numpy arrays by column name.
py::dict parse_csv(const std::string& text) {
  py::dict out;
  const std::size_t eol = text.find('\n');
  if (eol == std::string::npos) return out;
  std::vector<std::string> names;
  {
    std::stringstream h(text.substr(0, eol));
    for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  }
  std::vector<std::vector<double>> cols(names.size());
  const char* p = text.data() + eol + 1;
  const char* end = text.data() + text.size();
  while (p < end) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      double v = 0.0;
      const auto [q, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) throw std::runtime_error("time series: not a number in column " + names[k]);
      cols[k].push_back(v);
      p = q;
      if (p < end && (*p == ',' || *p == '\n')) ++p;
    }
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    py::array_t<double> a(static_cast<py::ssize_t>(cols[k].size()));
    std::copy(cols[k].begin(), cols[k].end(), a.mutable_data());
    out[py::str(names[k])] = a;
  }
  return out;
}

/// One Simulation with a time series in memory and a tap on every wheel's controller.
class PySimulation {
 public:
  PySimulation(const LoadedScenario& s, bool csv) : loaded_(s) {
    sim_ = std::make_unique<tl::Simulation>(s.sc, csv ? &csv_ : nullptr);
    const std::size_t n = sim_->state().wheels.size();
    taps_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sim_->set_controller(i, std::make_unique<Recording>(sim_->set_controller(i, nullptr), &taps_[i]));
  }
  std::size_t wheels() const { return taps_.size(); }

  void step(long n) {
    check_usable();
    for (long k = 0; k < n && !sim_->done(); ++k) guarded([&] { sim_->step(); });
  }
  void run_until(double t) {
    check_usable();
    const double half = 0.5 * loaded_.sc.sim.dt;
    while (!sim_->done() && sim_->t() < t - half) guarded([&] { sim_->step(); });
  }
  void run() {
    check_usable();
    while (!sim_->done()) guarded([&] { sim_->step(); });
  }
  void set_controller(const py::object& obj, std::optional<std::size_t> wheel) {
    check_usable();
    if (wheel && *wheel >= taps_.size())
      throw py::index_error("wheel " + std::to_string(*wheel) + ": the plant has " + std::to_string(taps_.size()) +
                            " wheel(s) (0 the quarter car; car 0 FL, 1 FR, 2 RL, 3 RR)");
    if (py::hasattr(obj, "reset")) obj.attr("reset")();  // once per registration
    for (std::size_t i = 0; i < taps_.size(); ++i)
      if (!wheel || *wheel == i) sim_->set_controller(i, std::make_unique<PyController>(obj, &taps_[i]));
  }
  std::optional<Measurement> measurement(std::size_t i) const {
    at(i);
    return taps_[i].seen ? std::optional<Measurement>(taps_[i].m) : std::nullopt;
  }
  WheelCommand command(std::size_t i) const { return sim_->command(at(i)); }
  py::dict demand() const {
    const tl::DriverDemand& d = sim_->demand();
    py::list brake, drive;
    for (const auto& w : d.wheels) {
      brake.append(w.brake);
      drive.append(w.drive);
    }
    py::dict r;
    r["brake"] = brake;
    r["drive"] = drive;
    r["steer"] = d.steer;
    r["braking"] = d.braking;
    return r;
  }
  const tl::Simulation& sim() const { return *sim_; }
  py::tuple result() const {
    const tl::RunResult r = tl::complete_result(*sim_);
    return py::make_tuple(static_cast<int>(r.status), r.message, tl::summary_json(sim_->scenario(), r));
  }
  std::string csv_text() {
    sim_->finish_output();
    return csv_.str();
  }
  py::dict series() { return parse_csv(csv_text()); }

 private:
  std::size_t at(std::size_t i) const {
    if (i >= taps_.size()) throw py::index_error("wheel " + std::to_string(i) + ": the plant has " + std::to_string(taps_.size()) + " wheel(s)");
    return i;
  }
  void check_usable() const {
    if (broken_) throw std::runtime_error("the simulation stopped in the middle of a step (a controller raised): make a new Simulation");
  }
  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (...) {
      broken_ = true;
      throw;
    }
  }

  LoadedScenario loaded_;
  std::ostringstream csv_;  // declared before sim_: outlives it
  std::vector<Tap> taps_;
  std::unique_ptr<tl::Simulation> sim_;
  bool broken_ = false;
};

/// A built-in law (the scenario's, for one wheel), callable from Python.
class BuiltinController {
 public:
  BuiltinController(const LoadedScenario& s, int wheel) : c_(tl::make_controller(s.sc, wheel)) {}
  void reset() { c_->reset(); }
  WheelCommand update(const Measurement& m) { return c_->update(m, m.dt); }

 private:
  std::unique_ptr<WheelController> c_;
};

/// Run a CLI command with its standard output and error captured; (exit status, out, err).
py::tuple run_cli(const std::vector<std::string>& args, bool sweep) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  int rc = 5;
  {
    struct Swap {  // restored whatever happens
      std::ostream& s;
      std::streambuf* old;
      ~Swap() { s.rdbuf(old); }
    };
    const Swap so{std::cout, std::cout.rdbuf(out.rdbuf())};
    const Swap se{std::cerr, std::cerr.rdbuf(err.rdbuf())};
    py::gil_scoped_release nogil;
    rc = sweep ? tl::cli::sweep_main(static_cast<int>(a.size()), argv.data())
               : tl::cli::run_main(static_cast<int>(a.size()), argv.data());
  }
  return py::make_tuple(rc, out.str(), err.str());
}

LoadedScenario load(const std::string& file, const std::vector<std::pair<std::string, std::string>>& ov) {
  LoadedScenario s;
  for (const auto& [k, v] : ov) s.overrides.push_back({k, v});
  s.sc = tl::load_scenario(file, s.overrides);
  s.from_file = true;
  return s;
}

LoadedScenario load_text(const std::string& text, const std::string& file, const std::vector<std::pair<std::string, std::string>>& ov) {
  LoadedScenario s;
  for (const auto& [k, v] : ov) s.overrides.push_back({k, v});
  s.sc = tl::load_scenario_text(text, file, s.overrides);
  return s;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "tractionlab's compiled core (use the package tractionlab; docs/python.md)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tl::ScenarioError& e) {
      // tractionlab.ScenarioError (the package's, with file, line, column, message).
      const py::object cls = py::module_::import("tractionlab.errors").attr("ScenarioError");
      PyErr_SetObject(cls.ptr(), py::str(e.what()).ptr());
    }
  });

  py::enum_<tl::ctrl::Phase>(m, "Phase", "which law regulates now (Inactive: the driver's demand passes through)")
      .value("Inactive", tl::ctrl::Phase::Inactive)
      .value("Braking", tl::ctrl::Phase::Braking)
      .value("Traction", tl::ctrl::Phase::Traction);
  py::enum_<tl::ctrl::Valve>(m, "Valve", "Torque: brake_torque is the request; Build, Hold, Dump: a hydraulic modulator's valves")
      .value("Torque", tl::ctrl::Valve::Torque)
      .value("Build", tl::ctrl::Valve::Build)
      .value("Hold", tl::ctrl::Valve::Hold)
      .value("Dump", tl::ctrl::Valve::Dump);

  py::class_<Measurement>(m, "Measurement", "what one control tick sees (tl::ctrl::WheelMeasurement, docs/python.md)")
      .def(py::init([](double t, double v, double wheel_speed, double brake_demand, double drive_demand, int wheel,
                       bool v_estimated, double ax, double ay, double yaw_rate, double brake_pressure, double dt) {
             Measurement x;
             x.t = t, x.v = v, x.wheel_speed = wheel_speed, x.brake_demand = brake_demand, x.drive_demand = drive_demand;
             x.wheel = wheel, x.v_estimated = v_estimated, x.ax = ax, x.ay = ay, x.yaw_rate = yaw_rate;
             x.brake_pressure = brake_pressure, x.dt = dt;
             return x;
           }),
           py::kw_only(), py::arg("t") = 0.0, py::arg("v") = 0.0, py::arg("wheel_speed") = 0.0, py::arg("brake_demand") = 0.0,
           py::arg("drive_demand") = 0.0, py::arg("wheel") = 0, py::arg("v_estimated") = false, py::arg("ax") = 0.0,
           py::arg("ay") = 0.0, py::arg("yaw_rate") = 0.0, py::arg("brake_pressure") = 0.0, py::arg("dt") = 0.0)
      .def_readwrite("t", &Measurement::t, "time, s")
      .def_readwrite("v", &Measurement::v, "vehicle speed over ground at the hub, m/s, positive forward (ISO x)")
      .def_readwrite("wheel_speed", &Measurement::wheel_speed, "circumferential wheel speed r w, m/s, positive rolling forward")
      .def_readwrite("brake_demand", &Measurement::brake_demand, "driver's brake torque demand, N m, magnitude (>= 0)")
      .def_readwrite("drive_demand", &Measurement::drive_demand, "driver's drive torque demand, N m, positive forward")
      .def_readwrite("wheel", &Measurement::wheel, "wheel index: 0 the quarter car; car 0 FL, 1 FR, 2 RL, 3 RR")
      .def_readwrite("v_estimated", &Measurement::v_estimated, "true when v is the ECU's estimate, false when the true speed")
      .def_readwrite("ax", &Measurement::ax, "sensed longitudinal acceleration of the body, m/s^2, positive forward (0: no sensor)")
      .def_readwrite("ay", &Measurement::ay, "sensed lateral acceleration of the body, m/s^2, positive left (0: no sensor)")
      .def_readwrite("yaw_rate", &Measurement::yaw_rate, "sensed yaw rate, rad/s, positive counter-clockwise from above (0: no sensor)")
      .def_readwrite("brake_pressure", &Measurement::brake_pressure, "wheel-cylinder pressure, Pa, >= 0 (0 with the torque actuator)")
      .def_readwrite("dt", &Measurement::dt, "time since the previous control tick, s")
      .def("__repr__", [](const Measurement& x) {
        std::ostringstream s;
        s.precision(17);
        s << "Measurement(t=" << x.t << ", v=" << x.v << ", wheel_speed=" << x.wheel_speed << ", brake_demand=" << x.brake_demand
          << ", drive_demand=" << x.drive_demand << ", wheel=" << x.wheel << ", dt=" << x.dt << ")";
        return s.str();
      });

  py::class_<WheelCommand>(m, "Command", "what one control tick returns (tl::ctrl::WheelCommand, docs/python.md)")
      .def(py::init([](double brake_torque, double drive_torque, tl::ctrl::Phase phase, double slip_ref, double mu_est,
                       double control, tl::ctrl::Valve valve) {
             WheelCommand c;
             c.brake_torque = brake_torque, c.drive_torque = drive_torque, c.phase = phase, c.slip_ref = slip_ref;
             c.mu_est = mu_est, c.control = control, c.valve = valve;
             return c;
           }),
           py::kw_only(), py::arg("brake_torque") = 0.0, py::arg("drive_torque") = 0.0,
           py::arg("phase") = tl::ctrl::Phase::Inactive, py::arg("slip_ref") = 0.0, py::arg("mu_est") = 0.0,
           py::arg("control") = 0.0, py::arg("valve") = tl::ctrl::Valve::Torque)
      .def_readwrite("brake_torque", &WheelCommand::brake_torque, "friction brake capacity, N m, magnitude; held to [0, T_max]")
      .def_readwrite("drive_torque", &WheelCommand::drive_torque, "drive torque, N m, positive forward")
      .def_readwrite("phase", &WheelCommand::phase, "which law regulates now (Inactive: the driver passes through)")
      .def_readwrite("slip_ref", &WheelCommand::slip_ref, "slip reference, paper sign (positive braking), 1; 0 when inactive")
      .def_readwrite("mu_est", &WheelCommand::mu_est, "friction estimate, 1 (0: none)")
      .def_readwrite("control", &WheelCommand::control, "the control term u, N m, signed")
      .def_readwrite("valve", &WheelCommand::valve, "Torque, or a hydraulic modulator's valve state")
      .def("__repr__", [](const WheelCommand& c) {
        std::ostringstream s;
        s.precision(17);
        s << "Command(brake_torque=" << c.brake_torque << ", drive_torque=" << c.drive_torque
          << ", phase=" << static_cast<int>(c.phase) << ", slip_ref=" << c.slip_ref << ", mu_est=" << c.mu_est
          << ", control=" << c.control << ")";
        return s.str();
      });

  py::class_<tl::WheelState>(m, "WheelState", "one wheel's true state (tl::WheelState)")
      .def_readonly("omega", &tl::WheelState::omega, "spin rate about the axle, rad/s, positive rolling forward")
      .def_readonly("spin_angle", &tl::WheelState::spin_angle, "integrated spin, rad")
      .def_readonly("speed", &tl::WheelState::speed, "circumferential speed r w, m/s")
      .def_readonly("ground_speed", &tl::WheelState::ground_speed, "hub speed over ground along the wheel's heading, m/s")
      .def_readonly("slip", &tl::WheelState::slip, "kinematic slip (v - r w) / max(|v|, |r w|, 0.01), positive braking, 1")
      .def_readonly("transient_slip", &tl::WheelState::transient_slip, "the tire's relaxed slip, 1")
      .def_readonly("fx", &tl::WheelState::fx, "longitudinal tire force, N, forward positive (last step)")
      .def_readonly("fz", &tl::WheelState::fz, "normal load, N, up positive (last step)")
      .def_readonly("mu", &tl::WheelState::mu, "road friction under the wheel, 1 (last step)")
      .def_readonly("brake_torque", &tl::WheelState::brake_torque, "brake torque that acted, N m, signed about +y")
      .def_readonly("rolling_resistance", &tl::WheelState::rolling_resistance, "F_rr, N, positive opposing motion")
      .def_readonly("fy", &tl::WheelState::fy, "lateral tire force, N, left positive (car)")
      .def_readonly("slip_angle", &tl::WheelState::slip_angle, "rad (car)")
      .def_readonly("steer", &tl::WheelState::steer, "road-wheel steer angle, rad, positive left (car)");

  py::class_<tl::PlantState>(m, "PlantState", "the plant's true state (tl::PlantState)")
      .def_readonly("t", &tl::PlantState::t, "s")
      .def_readonly("x", &tl::PlantState::x, "position along the road, m")
      .def_readonly("y", &tl::PlantState::y, "world y (left), m")
      .def_readonly("z", &tl::PlantState::z, "height of the centre of mass, m")
      .def_readonly("v", &tl::PlantState::v, "forward speed along the heading, m/s")
      .def_readonly("vy", &tl::PlantState::vy, "lateral speed, m/s, positive left")
      .def_readonly("a", &tl::PlantState::a, "forward acceleration over the last step, m/s^2")
      .def_readonly("ax", &tl::PlantState::ax, "longitudinal acceleration, chassis frame, m/s^2")
      .def_readonly("ay", &tl::PlantState::ay, "lateral acceleration, chassis frame, m/s^2, positive left")
      .def_readonly("yaw", &tl::PlantState::yaw, "heading, rad, positive left")
      .def_readonly("yaw_rate", &tl::PlantState::yaw_rate, "rad/s, positive left")
      .def_readonly("pitch", &tl::PlantState::pitch, "rad, positive nose down")
      .def_readonly("roll", &tl::PlantState::roll, "rad, positive right side down")
      .def_readonly("air_drag", &tl::PlantState::air_drag, "N, positive opposing motion")
      .def_property_readonly("wheels", [](const tl::PlantState& s) { return s.wheels; }, "list of WheelState");

  py::class_<LoadedScenario>(m, "Scenario", "a loaded, validated scenario (tractionlab.load)")
      .def_property_readonly("name", [](const LoadedScenario& s) { return s.sc.name; })
      .def_property_readonly("description", [](const LoadedScenario& s) { return s.sc.description; })
      .def_property_readonly("file", [](const LoadedScenario& s) { return s.sc.file; })
      .def_property_readonly("from_file", [](const LoadedScenario& s) { return s.from_file; })
      .def_property_readonly("overrides", [](const LoadedScenario& s) {
        std::vector<std::pair<std::string, std::string>> r;
        for (const auto& o : s.overrides) r.emplace_back(o.path, o.value);
        return r;
      })
      .def_property_readonly("model", [](const LoadedScenario& s) { return std::string(tl::name_of(s.sc.vehicle.model)); })
      .def_property_readonly("plant", [](const LoadedScenario& s) { return std::string(tl::name_of(s.sc.sim.plant)); })
      .def_property_readonly("controller", [](const LoadedScenario& s) { return std::string(tl::name_of(s.sc.controller.type)); })
      .def_property_readonly("wheels", [](const LoadedScenario& s) { return s.sc.car() ? 4 : 1; })
      .def_property_readonly("dt", [](const LoadedScenario& s) { return s.sc.sim.dt; }, "physics step, s")
      .def_property_readonly("duration", [](const LoadedScenario& s) { return s.sc.sim.duration; }, "s")
      .def_property_readonly("control_rate", [](const LoadedScenario& s) { return s.sc.controller.rate; }, "Hz")
      .def_property_readonly("output_rate", [](const LoadedScenario& s) { return s.sc.sim.output_rate; }, "Hz or None (every step)")
      .def_property_readonly("stop_speed", [](const LoadedScenario& s) { return s.sc.sim.stop_speed; }, "m/s")
      .def_property_readonly("initial_speed", [](const LoadedScenario& s) { return s.sc.initial_speed; }, "m/s")
      .def_property_readonly("mass", [](const LoadedScenario& s) { return s.sc.vehicle.mass; }, "kg (quarter car)")
      .def_property_readonly("wheel_radius", [](const LoadedScenario& s) { return s.sc.vehicle.wheel_radius; }, "m (quarter car)")
      .def_property_readonly("max_brake_torque", [](const LoadedScenario& s) { return s.sc.vehicle.max_brake_torque; }, "T_max, N m")
      .def("__repr__", [](const LoadedScenario& s) { return "<tractionlab.Scenario '" + s.sc.name + "' from " + s.sc.file + ">"; });

  py::class_<PySimulation>(m, "Simulation", "the CLI's loop, stepped from Python (docs/python.md)")
      .def(py::init<const LoadedScenario&, bool>(), py::arg("scenario"), py::arg("csv") = true)
      .def("step", &PySimulation::step, py::arg("n") = 1, "n physics steps (fewer if the run ends)")
      .def("run_until", &PySimulation::run_until, py::arg("t"), "step until t (s) or the end of the run")
      .def("run", &PySimulation::run, "step to the end of the run")
      .def("set_controller", &PySimulation::set_controller, py::arg("controller"), py::arg("wheel") = py::none())
      .def("measurement", &PySimulation::measurement, py::arg("wheel") = 0)
      .def("command", &PySimulation::command, py::arg("wheel") = 0)
      .def_property_readonly("demand", &PySimulation::demand)
      .def_property_readonly("done", [](const PySimulation& s) { return s.sim().done(); })
      .def_property_readonly("t", [](const PySimulation& s) { return s.sim().t(); })
      .def_property_readonly("state", [](const PySimulation& s) { return s.sim().state(); })
      .def_property_readonly("wheels", [](const PySimulation& s) { return s.sim().state().wheels; })
      .def_property_readonly("n_wheels", &PySimulation::wheels)
      .def("_result", &PySimulation::result)
      .def("csv_text", &PySimulation::csv_text, "the time series so far, as the CLI's timeseries.csv")
      .def("_series", &PySimulation::series);

  py::class_<BuiltinController>(m, "BuiltinController", "the scenario's own law for one wheel (the C++ controller)")
      .def(py::init<const LoadedScenario&, int>(), py::arg("scenario"), py::arg("wheel") = 0)
      .def("reset", &BuiltinController::reset)
      .def("update", &BuiltinController::update, py::arg("measurement"));

  m.def("_load", &load, py::arg("file"), py::arg("overrides"));
  m.def("_load_text", &load_text, py::arg("text"), py::arg("file"), py::arg("overrides"));
  m.def("_parse_csv", &parse_csv, py::arg("text"));
  m.def("_run_dir", [](const LoadedScenario& s, const std::string& dir, bool csv) {
    tl::DirRun run(s.sc, dir, csv);
    run.sim().run();
    const tl::RunResult r = tl::complete_result(run.sim());
    run.finish(r);
    return py::make_tuple(static_cast<int>(r.status), r.message, tl::summary_json(s.sc, r));
  });
  m.def("_run_cli", &run_cli, py::arg("args"), py::arg("sweep"));
}
