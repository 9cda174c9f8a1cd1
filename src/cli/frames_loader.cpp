#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "frames.hpp"

namespace tl::cli {

std::unique_ptr<FrameRecorderApi> make_frame_recorder(const FrameRequest& req, const Scenario& sc,
                                                      const std::vector<std::string>& labels) {
  // The module sits beside the executable in the build tree; an install puts it in
  // TL_FRAMES_MODULE_RELDIR (LIBDIR/tractionlab) relative to the executable's folder.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir = ec ? std::filesystem::path(".") : exe.parent_path();
  std::string path = dir / "libtractionlab_frames.so";
#ifdef TL_FRAMES_MODULE_RELDIR
  if (!std::filesystem::exists(path)) path = (dir / TL_FRAMES_MODULE_RELDIR / "libtractionlab_frames.so").lexically_normal();
#endif
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = ::dlerror();
    throw std::runtime_error("cannot load the renderer module " + path + ": " + (why ? why : "unknown error") +
                             " (rebuild with -DTL_ENABLE_RENDER=ON)");
  }
  auto make = reinterpret_cast<MakeRecorderFn>(::dlsym(h, kMakeRecorderSymbol));
  if (!make) throw std::runtime_error("the renderer module " + path + " has no " + kMakeRecorderSymbol);
  // The module stays loaded for the life of the process (its sinks own threads).
  return std::unique_ptr<FrameRecorderApi>(make(&req, &sc, &labels));
}

}  // namespace tl::cli
