// What a run will write, estimated before it starts (so a run that cannot fit is
// refused with exit 2 instead of filling the disk for hours): the time series'
// rows x columns x bytes a field, summary.json, and PNG frames.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tractionlab/scenario/scenario.hpp"

namespace tl {

/// Bytes a field of timeseries.csv takes on average, separator included (measured:
/// 13.3 for the paper scenario, 15.1 for the car's; rounded up).
inline constexpr double kCsvBytesPerField = 16.0;
/// Bytes a pixel of a PNG frame takes (the renderer's frames compress to ~0.1-0.5; the bound is 1).
inline constexpr double kPngBytesPerPixel = 1.0;
/// Upper bound of an mp4 (libx264 ultrafast) a frame, per pixel. Measured on 20 Dec 2026:
/// 0.0037 (the paper scenario, two views, 961 frames of 1280x720: 3.27 MB) and 0.0024
/// (the car, chase camera, 361 frames: 0.79 MB); the bound allows 13 times that.
inline constexpr double kVideoBytesPerPixel = 0.05;

/// The columns of timeseries.csv (sim/simulation.cpp's header: 19 for one wheel, 85 for the car).
std::size_t csv_columns(const Scenario& sc);
/// The rows of timeseries.csv if the run lasts sim.duration: the header, the first row and one every output step.
double csv_rows(const Scenario& sc);
/// Bytes of one run's folder: timeseries.csv (if csv) and summary.json.
double run_output_bytes(const Scenario& sc, bool csv);
/// Bytes of the PNG frames of a run of sc (render: width x height x kPngBytesPerPixel a frame).
double frame_bytes(const Scenario& sc);
/// Bytes of a run's video (kVideoBytesPerPixel a pixel of each frame).
double video_bytes(const Scenario& sc);
/// Free bytes for an unprivileged writer (statvfs f_bavail x f_frsize) on the file
/// system that holds PATH or, if PATH does not exist yet, its nearest existing parent;
/// empty where unknown (a file system of no size, such as /proc: its writes fail as they do).
std::optional<double> free_bytes(const std::string& path);
/// "139 GB" style: 3 significant digits, decimal units.
std::string human_bytes(double bytes);

}  // namespace tl
