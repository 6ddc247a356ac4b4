// ProgressLine::on_terminal (report/output.hpp): a progress line on standard error only when it is
// a terminal. With stderr a file (as under ctest, a pipe, CI) nothing is drawn, even after the
// second of quiet; with stderr a pseudo-terminal the same calls draw the line.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "meridian/report/output.hpp"
#include "temp_dir.hpp"

using meridian::ProgressLine;

namespace {

// Points fd 2 at `fd` for its lifetime.
class StderrTo {
 public:
  explicit StderrTo(int fd) : saved_(::dup(STDERR_FILENO)) {
    std::fflush(stderr);
    ::dup2(fd, STDERR_FILENO);
  }
  ~StderrTo() {
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }
  StderrTo(const StderrTo&) = delete;
  StderrTo& operator=(const StderrTo&) = delete;

 private:
  int saved_;
};

// Past the line's second of quiet (ProgressLine draws nothing in a job's first second).
void wait_past_quiet() { std::this_thread::sleep_for(std::chrono::milliseconds(1100)); }

}  // namespace

TEST(TerminalProgress, NothingIsDrawnWhenStderrIsNoTerminal) {
  const std::filesystem::path path = meridian::test::tmp("progress.txt");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  {
    const StderrTo redirect(fd);
    ASSERT_EQ(::isatty(STDERR_FILENO), 0);
    ProgressLine line = ProgressLine::on_terminal("simulate");
    EXPECT_FALSE(line.callback());  // the library is then not even asked for progress
    EXPECT_FALSE(line.fraction_callback());
    EXPECT_FALSE(line.count_callback());
    wait_past_quiet();
    line.update(1, 2);
    line.fraction(0.5);
    line.count(20000000);
    line.clear();
  }
  ::close(fd);
  EXPECT_EQ(std::filesystem::file_size(path), 0u);
  std::filesystem::remove(path);
}

TEST(TerminalProgress, ATerminalGetsTheLine) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_TRUE(master >= 0 && ::grantpt(master) == 0 && ::unlockpt(master) == 0) << "no pseudo-terminal (/dev/ptmx)";
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  std::string drawn;
  {
    const StderrTo redirect(slave);
    ProgressLine line = ProgressLine::on_terminal("solve");
    ASSERT_TRUE(line.count_callback());
    wait_past_quiet();
    line.count_callback()(20000000);
  }  // the destructor erases the line
  char buf[256];
  const ssize_t n = ::read(master, buf, sizeof buf);
  ASSERT_GT(n, 0);
  drawn.assign(buf, static_cast<std::size_t>(n));
  // The count in two significant digits (progress_counts), no percentage or ETA: the total is unknown.
  EXPECT_NE(drawn.find("\rsolve: 2e7 samples\033[K"), std::string::npos) << drawn;
  ::close(slave);
  ::close(master);
}
