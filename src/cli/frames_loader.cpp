#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "frames.hpp"
#include "options.hpp"
#include "tractionlab/io/error.hpp"

namespace tl::cli {
namespace {

// The renderer's errors in the terms of the exit-code table: a bad render option
// (std::invalid_argument) is bad input, any other failure to produce the frames or
// the video (a folder, libpng, OSMesa, ffmpeg) an I/O failure; a module that cannot
// be loaded is refused like a build without the renderer (bad input, exit 2).
// Messages unchanged.
template <class F>
auto translated(F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  } catch (const io::IoError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw io::IoError(e.what());
  }
}

class TranslatingRecorder final : public FrameRecorderApi {
 public:
  explicit TranslatingRecorder(std::unique_ptr<FrameRecorderApi> inner) : inner_(std::move(inner)) {}
  void observe(const std::vector<const Simulation*>& sims) override {
    translated([&] { inner_->observe(sims); });
  }
  void finish(const std::vector<const Simulation*>& sims) override {
    translated([&] { inner_->finish(sims); });
  }
  int frames() const override { return inner_->frames(); }

 private:
  std::unique_ptr<FrameRecorderApi> inner_;
};

}  // namespace

std::unique_ptr<FrameRecorderApi> make_frame_recorder(const FrameRequest& req, const Scenario& sc,
                                                      const std::vector<std::string>& labels) {
  // The module sits beside the executable in the build tree; an install puts it in
  // TL_FRAMES_MODULE_RELDIR (LIBDIR/tractionlab) relative to the executable's folder.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir = ec ? std::filesystem::path(".") : exe.parent_path();
  std::string path = dir / "libtractionlab_frames.so";
#ifdef TL_FRAMES_MODULE_RELDIR
  // The installed location only where it exists: otherwise the message names the build tree's.
  const std::filesystem::path installed = (dir / TL_FRAMES_MODULE_RELDIR / "libtractionlab_frames.so").lexically_normal();
  if (!std::filesystem::exists(path) && std::filesystem::exists(installed)) path = installed.string();
#endif
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = ::dlerror();
    throw InputError("cannot load the renderer module " + path + ": " + (why ? why : "unknown error") +
                             " (rebuild with -DTL_ENABLE_RENDER=ON)");
  }
  auto abi = reinterpret_cast<AbiFn>(::dlsym(h, kAbiSymbol));
  if (!abi || frames_abi() != abi())
    throw InputError("the renderer module " + path + " was built from other sources than this tractionlab (layout " +
                     (abi ? std::string(abi()) : std::string("unknown: no ") + kAbiSymbol) + ", expected " + frames_abi() +
                     "): rebuild it with this tractionlab, or remove it");
  auto make = reinterpret_cast<MakeRecorderFn>(::dlsym(h, kMakeRecorderSymbol));
  if (!make) throw InputError("the renderer module " + path + " has no " + kMakeRecorderSymbol);
  // The module stays loaded for the life of the process (its sinks own threads).
  auto* rec = translated([&] { return make(&req, &sc, &labels); });
  return std::make_unique<TranslatingRecorder>(std::unique_ptr<FrameRecorderApi>(rec));
}

}  // namespace tl::cli
