#include "exit_codes.hpp"

#include <yaml-cpp/exceptions.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>

#include "options.hpp"
#include "tractionlab/io/error.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/sim/simulation.hpp"
#include "tractionlab/study/sweep_spec.hpp"

namespace tl::cli {

// A run's status is its exit status.
static_assert(static_cast<int>(RunStatus::Ok) == kExitOk);
static_assert(static_cast<int>(RunStatus::ExpectationFailed) == kExitExpectationFailed);
static_assert(static_cast<int>(RunStatus::NonFinite) == kExitNonFinite);

int report_exception(const std::string& prefix) {
  try {
    throw;
  } catch (const ScenarioError& e) {  // FILE:LINE:COL: what (expected ...)
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << prefix << e.what() << "\n";
    return kExitBadInput;
  } catch (const sweep::SweepError& e) {
    std::cerr << prefix << e.what() << "\n";
    return kExitBadInput;
  } catch (const YAML::Exception& e) {  // a YAML file the loader did not already explain
    std::cerr << prefix << e.what() << "\n";
    return kExitBadInput;
  } catch (const io::IoError& e) {
    std::cerr << prefix << e.what() << "\n";
    return kExitIoFailure;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder that cannot be made, a rename
    std::cerr << prefix << e.what() << "\n";
    return kExitIoFailure;
  } catch (const std::bad_alloc& e) {
    std::cerr << prefix << "out of memory (" << e.what() << ")\n";
    return kExitInternal;
  } catch (const std::exception& e) {  // std::length_error, std::logic_error, ...
    std::cerr << prefix << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << prefix << "unknown exception\n";
    return kExitInternal;
  }
}

int check_stdout(int rc) {
  errno = 0;
  std::cout.flush();
  const bool lost = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!lost) return rc;
  const int e = errno;
  std::cerr << "tractionlab: error writing the standard output" << (e ? std::string(": ") + std::strerror(e) : "") << "\n";
  return kExitIoFailure;
}

}  // namespace tl::cli
