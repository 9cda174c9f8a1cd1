// src/io and the gnuplot quoting: atomic writes that never follow a planted link,
// every write checked, a process runner without a shell.
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/io/format.hpp"
#include "tractionlab/io/process.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/report/gnuplot.hpp"

namespace fs = std::filesystem;

namespace tl::io {
namespace {

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tl-io-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string slurp(const std::string& p) { return read_file(p); }
  std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(IoTest, WritesWholeFilesAndLeavesNoTemporary) {
  for (Writers w : {Writers::One, Writers::Shared}) {
    write_file_atomic(path("a.txt"), "first\n", w);
    write_file_atomic(path("a.txt"), "second\n", w);
    EXPECT_EQ(slurp(path("a.txt")), "second\n");
    EXPECT_EQ(entries(), 1u);
  }
}

TEST_F(IoTest, APlantedLinkAtTheTemporaryNameIsNeverFollowed) {
  std::ofstream(path("target")) << "precious\n";
  fs::create_symlink(path("target"), path("out.json.part"));
  write_file_atomic(path("out.json"), "{}\n");
  EXPECT_EQ(slurp(path("target")), "precious\n");
  EXPECT_EQ(slurp(path("out.json")), "{}\n");
  EXPECT_FALSE(fs::is_symlink(path("out.json")));

  fs::create_symlink(path("target"), path("series.csv.part"));
  {
    PendingFile f(path("series.csv"));
    f.stream() << "t,v\n0,1\n";
    f.commit();
  }
  EXPECT_EQ(slurp(path("target")), "precious\n");
  EXPECT_EQ(slurp(path("series.csv")), "t,v\n0,1\n");
}

TEST_F(IoTest, ALeftoverTemporaryIsReplacedButADirectoryThereIsAnError) {
  std::ofstream(path("s.json.part")) << "{\"status\": \"ok\", \"trunc";  // a run killed mid-write
  write_file_atomic(path("s.json"), "{}\n");
  EXPECT_EQ(slurp(path("s.json")), "{}\n");
  EXPECT_FALSE(fs::exists(path("s.json.part")));

  fs::create_directories(path("d.json.part"));
  try {
    write_file_atomic(path("d.json"), "{}\n");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + path("d.json.part"));
  }
  EXPECT_TRUE(fs::is_directory(path("d.json.part")));
}

TEST_F(IoTest, AnUncommittedPendingFileLeavesNothing) {
  {
    PendingFile f(path("x.csv"));
    f.stream() << "partial";
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(IoTest, AFullDeviceIsAnError) {
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  const std::string data(100000, 'x');
  errno = 0;
  EXPECT_FALSE(write_all(fd, data.data(), data.size()));
  EXPECT_EQ(errno, ENOSPC);
  ::close(fd);
}

TEST_F(IoTest, AFolderThatCannotBeWrittenIsAnError) {
  EXPECT_THROW(write_file_atomic(path("no/such/folder/f.txt"), "x"), IoError);
  EXPECT_THROW(PendingFile(path("no/such/folder/f.csv")), IoError);
  EXPECT_THROW(write_file_atomic("/proc/self/f.txt", "x"), IoError);  // read-only even for root
}

TEST_F(IoTest, ReadFileNamesWhatItCannotRead) {
  try {
    (void)read_file(path("missing"));
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + path("missing"));
  }
}

TEST(Format, JsonAndNumbers) {
  EXPECT_EQ(json_string("a\"b\\c\nd\x01"), "\"a\\\"b\\\\c\\nd\\u0001\"");
  EXPECT_EQ(json_number(std::nullopt), "null");
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(shortest(1e-300), "1e-300");
  EXPECT_EQ(table_number(3.14159265), "3.142");
  EXPECT_EQ(table_number(std::nullopt), "null");
}

TEST_F(IoTest, ProcessesGetTheirArgumentsVerbatimWithoutAShell) {
  ASSERT_TRUE(find_program("sh"));
  EXPECT_FALSE(find_program("tractionlab-no-such-program"));
  const std::string arg = "x'; touch " + path("PWNED") + "; echo '$(touch " + path("PWNED2") + ")`id`";
  EXPECT_EQ(run_process({"printf", "%s", arg}, {"/dev/null", path("out"), ""}), 0);
  EXPECT_EQ(slurp(path("out")), arg);
  EXPECT_FALSE(fs::exists(path("PWNED")));
  EXPECT_FALSE(fs::exists(path("PWNED2")));
  EXPECT_EQ(run_process({"sh", "-c", "exit 7"}), 7);
  EXPECT_EQ(run_process({"sh", "-c", "kill -9 $$"}), 128 + 9);
  EXPECT_THROW(run_process({"tractionlab-no-such-program"}), IoError);
}

TEST(Gnuplot, QuotesAreGnuplotStrings) {
  EXPECT_EQ(report::gp_quote("plots/a.png"), "'plots/a.png'");
  EXPECT_EQ(report::gp_quote("x'; touch PWNED; echo '"), "'x''; touch PWNED; echo '''");
  EXPECT_EQ(report::gp_quote("`id` \"$x\" @m"), "'`id` \"$x\" @m'");  // single quotes: no substitution
  EXPECT_EQ(report::gp_quote("a\nb'`\"\\"), "\"a\\012b'\\140\\042\\134\"");
}

TEST_F(IoTest, GnuplotReadsTheQuotedNamesBack) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const std::string weird = "q'\"`touch " + path("PWNED") + "`$(x);\nline";
  std::string script;
  script += "set print " + report::gp_quote(path("printed")) + "\n";
  script += "print " + report::gp_quote(weird) + "\n";
  report::run_gnuplot(dir_.string(), "t.gp", script);
  EXPECT_EQ(slurp(path("printed")), weird + "\n");
  EXPECT_FALSE(fs::exists(path("PWNED")));
  EXPECT_FALSE(fs::exists(path("gnuplot.log")));  // empty: removed

  try {
    report::run_gnuplot(dir_.string(), "bad.gp", "this is not gnuplot\n");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "gnuplot failed; see " + path("gnuplot.log"));
  }
  EXPECT_NE(slurp(path("gnuplot.log")), "");
}

}  // namespace
}  // namespace tl::io
