// Frame sinks: the simulation pushes plain snapshots, worker threads render them
// (OSMesa, llvmpipe) and encode them (PNG files or an ffmpeg subprocess). A run
// that makes no sink never creates a GL context.
#pragma once

#include <memory>
#include <string>

#include "tractionlab/render/snapshot.hpp"

namespace tl::render {

struct RenderOptions {
  int width = 1280, height = 720;   ///< output image size, px (> 0; video pads odd sizes to even)
  double fps = 30.0;                 ///< frames per simulated second (> 0)
  std::string camera = "chase";      ///< chase | side | top | trackside
  bool hud = true;                   ///< draw the text/bar overlay
  double skid_slip_threshold = 0.3;  ///< slip above which a wheel leaves a skid mark, 1 (a car's wheel:
                                     ///< sqrt(slip^2 + tan^2 slip_angle)); the marks darken up to slip 1
  bool forces = false;               ///< arrows of each tire's F_x and F_y in the road plane, |F| / F_z
  std::string layout = "split";      ///< several runs: split (a view each) | ghost (one view, the others translucent)
  bool progress = true;              ///< print "frames done / total, rate" to stderr on long renders
  int expected_frames = 0;           ///< for the progress line (0 = unknown)
};

/// Receives frames in time order. push() copies the frame and returns quickly
/// (it blocks only when the workers are several frames behind); rendering and
/// encoding run in worker threads.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Frames arrive in time order, one per output instant. Throws
  /// std::runtime_error if a worker has already failed (the same error finish() gives).
  virtual void push(const Frame& f) = 0;
  /// Drains the queues and joins the threads; throws std::runtime_error on any
  /// failure, including errors raised in the workers. Call once.
  virtual void finish() = 0;
};

/// PNG frames DIR/frame_000000.png, frame_000001.png, ... (DIR is created).
/// Throws std::runtime_error if DIR cannot be created or the GL context cannot.
std::unique_ptr<FrameSink> make_png_sink(const std::string& dir, const RenderOptions&, const RoadDescription&);

/// H.264 mp4 through ffmpeg (raw RGBA on its stdin, libx264, yuv420p, odd sizes
/// padded to even). Throws std::runtime_error naming the problem if ffmpeg is
/// not on PATH or the GL context cannot be created.
std::unique_ptr<FrameSink> make_video_sink(const std::string& mp4_path, const RenderOptions&, const RoadDescription&);

/// True when an executable `ffmpeg` is on PATH.
bool ffmpeg_available();

/// Throws std::invalid_argument naming the field if the options cannot be rendered
/// (size <= 0 or absurd, fps <= 0, unknown camera or layout). The sinks call it.
void validate(const RenderOptions&);

}  // namespace tl::render
