// Frames of a run for the renderer (render/): plain snapshots of the simulation,
// frame instants, and the sinks the command line asks for. The recorder lives
// in a module, libtractionlab_frames.so beside the executable, loaded (dlopen)
// only when frames are asked for: a run without frames neither creates a GL
// context nor loads OSMesa and LLVM (60 ms and 50 MB at every start otherwise).
// Built with the renderer only (TL_ENABLE_RENDER); without it the CLI refuses
// --frames/--video.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tractionlab/sim/simulation.hpp"

namespace tl::cli {

struct FrameRequest {
  std::string frames_dir;  ///< PNG frames here ("" = none)
  std::string video;       ///< mp4 here ("" = none)
  bool progress = true;
  bool any() const { return !frames_dir.empty() || !video.empty(); }
};

/// Renders runs stepped in lockstep: one view per simulation, side by side.
class FrameRecorderApi {
 public:
  virtual ~FrameRecorderApi() = default;
  /// Call after every lockstep step (and once before the first): pushes the
  /// frames whose instants t_k = k / fps have been reached.
  virtual void observe(const std::vector<const Simulation*>& sims) = 0;
  /// Pushes the remaining frames up to the scenario's duration (a stopped run
  /// stays where it stopped), then drains and joins the sinks; throws on failure.
  virtual void finish(const std::vector<const Simulation*>& sims) = 0;
  virtual int frames() const = 0;
};

/// Loads the module and makes a recorder; throws std::runtime_error naming the
/// module if it cannot be loaded (cli/frames_loader.cpp).
std::unique_ptr<FrameRecorderApi> make_frame_recorder(const FrameRequest& req, const Scenario& sc,
                                                      const std::vector<std::string>& labels);

/// The module's entry point (C linkage for dlsym).
using MakeRecorderFn = FrameRecorderApi* (*)(const FrameRequest*, const Scenario*, const std::vector<std::string>*);
inline constexpr const char* kMakeRecorderSymbol = "tractionlab_make_frame_recorder";

/// The layout the executable and the module share (the sizes of what crosses the
/// boundary): a module built from other sources, such as a stale
/// libtractionlab_frames.so beside a copied executable, is refused instead of
/// called (it crashed). The module answers it through kAbiSymbol.
inline std::string frames_abi() {
  return "tl-frames/1 " + std::to_string(sizeof(Scenario)) + " " + std::to_string(sizeof(Simulation)) + " " +
         std::to_string(sizeof(PlantState)) + " " + std::to_string(sizeof(FrameRequest)) + " " +
         std::to_string(sizeof(RenderSpec));
}
using AbiFn = const char* (*)();
inline constexpr const char* kAbiSymbol = "tractionlab_frames_abi";

class FrameRecorder final : public FrameRecorderApi {
 public:
  FrameRecorder(const FrameRequest& req, const Scenario& sc, const std::vector<std::string>& labels);
  ~FrameRecorder() override;
  void observe(const std::vector<const Simulation*>& sims) override;
  void finish(const std::vector<const Simulation*>& sims) override;
  int frames() const override { return next_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int next_ = 0;
  int total_ = 0;
  double fps_ = 30.0;
};

}  // namespace tl::cli
