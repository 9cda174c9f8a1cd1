// Private to the loader: the rules that span keys or sections, each a short
// named function that blames the path it is about (FILE:LINE:COL of its node,
// or the --set override that wrote it).
#pragma once

#include "reader.hpp"

namespace tl {

/// A name is an identifier (it names the output folder results/<name>).
void check_name(const Reader& r, const YAML::Node& n, const std::string& name);
/// Masses, axle positions.
void check_vehicle(const Reader& r, const YAML::Node& v, const Scenario& sc);
void check_road(const Reader& r, const YAML::Node& rd, const Scenario& sc);
void check_driver(const Reader& r, const YAML::Node& d, const Scenario& sc);
/// The hydraulic modulator replaces the car's brake lag and rate limit.
void check_brakes(const Reader& r, const YAML::Node& root, const Scenario& sc);
/// The plant for the model; the step, the run length, the control and output periods.
void check_timing(const Reader& r, const YAML::Node& root, const Scenario& sc);

/// The values computed from others, in one place: the controllers' models from
/// the vehicle and the tire, the torque limits, the tire's lateral friction.
void derive(Scenario& sc);

/// B, C, D, E (Sh = Sv = 0) of eq. (9) fitted to the pure longitudinal MF curve of a
/// .tir file at the load fz (N) and pressure (Pa; 0: INFLPRES), braking half:
/// D = peak / F_z, C from the sliding-to-peak ratio, B = K_xk / (C D F_z), E from the peak slip.
tire::MagicFormulaCoeffs fit_tir_curve(const tire::TirFile& t, double fz, double pressure);

}  // namespace tl
