// The `brakes:` section: which brake actuator turns the controllers' commands into
// wheel torque, and the hydraulic modulator's parameters (docs/brakes.md). Part of
// scenario.hpp. The torque actuator (the default) is the testbed as it always was:
// the commanded torque acts at once (the car: through vehicle.brakes.lag and
// rate_limit). The hydraulic one is the ABS/ESP modulator of sim/brake_actuator.hpp.
#pragma once

#include "tractionlab/scenario/choices.hpp"

namespace tl {

enum class BrakeActuator { Torque, Hydraulic };

inline constexpr Named<BrakeActuator> kBrakeActuators[] = {
    {"torque", BrakeActuator::Torque, "the commanded brake torque acts at once (the car: through vehicle.brakes.lag, rate_limit)"},
    {"hydraulic", BrakeActuator::Hydraulic, "master cylinder, inlet/outlet valves, caliper compliance, accumulator and pump (docs/brakes.md)"}};

/// The hydraulic modulator, per wheel (docs/brakes.md for the equations and the sources
/// of the typical values). The brake gain of a wheel is K = T_full / max_pressure, N m/Pa,
/// T_full its torque at full pedal (the car: vehicle.brakes.max_torque_front/rear; the
/// quarter car: vehicle.max_brake_torque).
struct HydraulicSpec {
  double max_pressure = 1.5e7;         ///< master-cylinder pressure at full pedal (the demand T_full), Pa (150 bar)
  double compliance = 1.0e-13;         ///< C = dV/dp of caliper, hose and fluid, per wheel, m^3/Pa (1 cm^3 per 100 bar)
  double fluid_density = 1050.0;       ///< rho of the brake fluid, kg/m^3 (DOT 4)
  double discharge_coefficient = 0.65; ///< Cd of both valve orifices, 1
  double inlet_diameter = 0.6e-3;      ///< inlet-valve orifice diameter, m
  double outlet_diameter = 0.8e-3;     ///< outlet-valve orifice diameter, m
  double valve_delay = 0.003;          ///< solenoid switching delay (command to flow), s
  double accumulator_pressure = 3.0e5; ///< low-pressure accumulator pressure, Pa (3 bar)
  double accumulator_volume = 3.0e-6;  ///< its capacity per wheel, m^3 (3 cm^3)
  double pump_flow = 1.0e-5;           ///< return-pump flow out of the accumulator per wheel, m^3/s (10 cm^3/s)
  double pump_pressure = 1.5e7;        ///< pressure the pump builds without the pedal (TCS), Pa
  double pressure_band = 1.0e5;        ///< inner pressure loop: |p_req - p| below it holds, Pa (1 bar)
  /// Active build (an ESP unit's, docs/brakes.md "Active build"): while a wheel's law is
  /// braking through the inner pressure loop and asks for more than the master cylinder
  /// gives, the pump (pump_pressure) is the inlet's source, as in TCS. Off: the modulator
  /// can only lower the driver's pressure (a plain ABS unit).
  bool active_build = false;
};

template <class V>
void describe(V& v, HydraulicSpec& h) {
  v.positive("max_pressure", h.max_pressure, "Pa", "master-cylinder pressure at full pedal (brake gain K = T_full / max_pressure)");
  v.positive("compliance", h.compliance, "m^3/Pa", "C = dV/dp of caliper, hose and fluid, per wheel");
  v.positive("fluid_density", h.fluid_density, "kg/m^3", "rho of the brake fluid");
  v.closed("discharge_coefficient", h.discharge_coefficient, 0.05, 1.0, "1", "Cd of the valve orifices");
  v.positive("inlet_diameter", h.inlet_diameter, "m", "inlet-valve orifice diameter");
  v.positive("outlet_diameter", h.outlet_diameter, "m", "outlet-valve orifice diameter");
  v.nonneg("valve_delay", h.valve_delay, "s", "solenoid switching delay, command to flow");
  v.nonneg("accumulator_pressure", h.accumulator_pressure, "Pa", "low-pressure accumulator pressure (the dump's floor)");
  v.positive("accumulator_volume", h.accumulator_volume, "m^3", "accumulator capacity per wheel");
  v.nonneg("pump_flow", h.pump_flow, "m^3/s", "return-pump flow out of the accumulator, per wheel");
  v.nonneg("pump_pressure", h.pump_pressure, "Pa", "pressure the pump builds without the pedal (TCS)");
  v.nonneg("pressure_band", h.pressure_band, "Pa", "inner pressure loop: |p_req - p| below it holds");
  v.flag("active_build", h.active_build, "the pump also builds while braking where the law asks more than the master cylinder (an ESP unit)");
  v.rule({"accumulator_pressure"}, true, [&] { return h.accumulator_pressure < h.max_pressure; },
         "'{P}.accumulator_pressure' must be below max_pressure");
}

struct BrakesSpec {
  BrakeActuator actuator = BrakeActuator::Torque;  ///< torque | hydraulic
  HydraulicSpec hydraulic{};
};

template <class V>
void describe(V& v, BrakesSpec& b) {
  v.choice("actuator", b.actuator, kBrakeActuators, "what turns the controllers' commands into brake torque");
  v.section("hydraulic", "the modulator (actuator: hydraulic; docs/brakes.md)", [&] { describe(v, b.hydraulic); });
}

}  // namespace tl
