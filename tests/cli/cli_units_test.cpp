// The command line's one option parser and its one exit-code table (src/cli/).
#include <yaml-cpp/yaml.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/exit_codes.hpp"
#include "cli/options.hpp"
#include "tractionlab/io/error.hpp"
#include "tractionlab/scenario/scenario.hpp"
#include "tractionlab/study/sweep_spec.hpp"

namespace tl::cli {
namespace {

struct Argv {
  std::vector<std::string> args;
  std::vector<char*> ptrs;
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    for (auto& s : args) ptrs.push_back(s.data());
    ptrs.push_back(nullptr);
  }
  int argc() const { return static_cast<int>(args.size()); }
  char** argv() { return ptrs.data(); }
};

std::string parse_error(OptionParser& p, std::vector<std::string> args) {
  Argv a(std::move(args));
  try {
    p.parse(a.argc(), a.argv(), 2);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionParser, CallsHandlersInOrderWithTheOptionAsTyped) {
  std::vector<std::string> seen;
  OptionParser p(" for sweep");
  p.flag("--quiet", [&] { seen.push_back("quiet"); })
      .value("--set", [&](const std::string& o, const std::string& v) { seen.push_back(o + "=" + v); }, OptionParser::Inline)
      .value("-j", [&](const std::string& o, const std::string& v) { seen.push_back(o + ":" + v); }, OptionParser::Attached)
      .value("--jobs", [&](const std::string& o, const std::string& v) { seen.push_back(o + ":" + v); })
      .positional([&](const std::string& s) { seen.push_back("file " + s); });
  Argv a({"tl", "sweep", "f.yaml", "--set", "a=1", "--set=b=2", "-j4", "-j", "-3", "--jobs", "2", "--quiet", ""});
  p.parse(a.argc(), a.argv(), 2);
  EXPECT_EQ(seen, (std::vector<std::string>{"file f.yaml", "--set=a=1", "--set=b=2", "-j:4", "-j:-3", "--jobs:2", "quiet", "file "}));
  EXPECT_EQ(parse_error(p, {"tl", "sweep", "--bogus"}), "unknown option '--bogus' for sweep");
  EXPECT_EQ(parse_error(p, {"tl", "sweep", "-j-1"}), "unknown option '-j-1' for sweep");
  EXPECT_EQ(parse_error(p, {"tl", "sweep", "--jobs=2"}), "unknown option '--jobs=2' for sweep");
  EXPECT_EQ(parse_error(p, {"tl", "sweep", "--set"}), "--set needs a value");
  EXPECT_EQ(parse_error(p, {"tl", "sweep", "-"}), "unknown option '-' for sweep");
}

int code_of(const std::function<void()>& thrower) {
  try {
    thrower();
  } catch (...) {
    return report_exception("test: ");
  }
  return -1;
}

TEST(ExitCodes, EveryExceptionHasItsRowOfTheTable) {
  EXPECT_EQ(code_of([] { throw ScenarioError("f.yaml:1:1: bad"); }), kExitBadInput);
  EXPECT_EQ(code_of([] { throw UsageError("unknown option"); }), kExitBadInput);
  EXPECT_EQ(code_of([] { throw InputError("no renderer"); }), kExitBadInput);
  EXPECT_EQ(code_of([] { throw sweep::SweepError("--grid"); }), kExitBadInput);
  EXPECT_EQ(code_of([] { (void)YAML::Load("a: [1, 2"); }), kExitBadInput);
  EXPECT_EQ(code_of([] { throw io::IoError("cannot write x"); }), kExitIoFailure);
  EXPECT_EQ(code_of([] {
              throw std::filesystem::filesystem_error("cannot create directories", "x",
                                                      std::make_error_code(std::errc::not_a_directory));
            }),
            kExitIoFailure);
  EXPECT_EQ(code_of([] { throw std::bad_alloc(); }), kExitInternal);
  EXPECT_EQ(code_of([] { (void)std::string().substr(1); }), kExitInternal);  // std::out_of_range
  EXPECT_EQ(code_of([] { std::vector<int> v; v.reserve(v.max_size() + 1); }), kExitInternal);  // std::length_error
  EXPECT_EQ(code_of([] { throw std::logic_error("a bug"); }), kExitInternal);
  EXPECT_EQ(code_of([] { throw 42; }), kExitInternal);
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitExpectationFailed, 1);
  EXPECT_EQ(kExitNonFinite, 3);
}

}  // namespace
}  // namespace tl::cli
