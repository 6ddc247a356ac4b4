// io/stop_signals.hpp: with a StopSignals alive the first SIGINT or SIGTERM is only recorded (the
// process goes on, a blocked read returns EINTR), a second one ends the process; without one every
// signal removes the registered temporaries (io/atomic_file.hpp) and ends the process. One handler
// decides, so the order of StopSignals and register_temporary does not matter.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "meridian/io/atomic_file.hpp"
#include "meridian/io/stop_signals.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using meridian::StopSignals;

namespace {

// A parent that ignores SIGINT or SIGTERM (a background job of a non-interactive shell) would make
// the handler keep ignoring them, as it must for a program run under nohup, and leave nothing to
// observe. This test program therefore starts with the default dispositions, restored at load time,
// before any test can install the handler.
const bool g_default_dispositions = [] {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) std::signal(sig, SIG_DFL);
  }
  return true;
}();

fs::path temp_file(const std::string& name) {
  const fs::path p = meridian::test::tmp(name);
  std::ofstream(p) << "partial\n";
  return p;
}

// Runs `child` in a forked process (which must end by a signal or _exit) and returns its wait status.
template <class F>
int in_child(F child) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    child();
    ::_exit(99);  // the signal did not end the child
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST(StopSignals, FirstSigintIsRecordedAndTheProcessGoesOn) {
  const StopSignals stop;
  EXPECT_FALSE(stop.requested());
  EXPECT_EQ(stop.signal(), 0);
  EXPECT_EQ(stop.exit_status(), 0);
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_TRUE(stop.requested());
  EXPECT_EQ(stop.signal(), SIGINT);
  EXPECT_EQ(stop.exit_status(), 130);
}

TEST(StopSignals, SigtermGives143AndANewStopSignalsStartsClear) {
  {
    const StopSignals stop;
    ASSERT_EQ(std::raise(SIGTERM), 0);
    EXPECT_EQ(stop.signal(), SIGTERM);
    EXPECT_EQ(stop.exit_status(), 143);
  }
  const StopSignals again;  // the signal of the last one is not this one's request
  EXPECT_FALSE(again.requested());
}

// Registering a temporary after the StopSignals (the handler installed "last" by the atomic files)
// leaves the stop request in place: the signal is recorded, the temporary kept.
TEST(StopSignals, ATemporaryRegisteredLaterDoesNotTakeTheSignalOver) {
  const StopSignals stop;
  const fs::path tmp = temp_file("meridian-stop-later");
  const int slot = meridian::register_temporary(tmp.string());
  ASSERT_GE(slot, 0);
  ASSERT_EQ(std::raise(SIGTERM), 0);
  EXPECT_EQ(stop.signal(), SIGTERM);
  EXPECT_TRUE(fs::exists(tmp));
  meridian::unregister_temporary(slot);
  fs::remove(tmp);
}

// No SA_RESTART: a read waiting on an empty pipe returns EINTR when the signal is recorded. A
// helper sends SIGTERM to this thread after 100 ms; should the read be restarted instead, the
// helper's byte (after 5 s) ends it and the test fails rather than hanging.
TEST(StopSignals, ABlockedReadReturnsEintr) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const StopSignals stop;
  const pthread_t reader = ::pthread_self();
  std::atomic<bool> read_returned{false};
  std::thread helper([reader, fd = fds[1], &read_returned] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::pthread_kill(reader, SIGTERM);
    for (int i = 0; i < 500 && !read_returned.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!read_returned.load()) {
      const char byte = 'x';
      (void)!::write(fd, &byte, 1);
    }
  });
  char c;
  const ssize_t n = ::read(fds[0], &c, 1);
  const int err = errno;
  read_returned.store(true);
  helper.join();
  EXPECT_EQ(n, -1);
  EXPECT_EQ(err, EINTR);
  EXPECT_EQ(stop.signal(), SIGTERM);
  ::close(fds[1]);
  ::close(fds[0]);
}

// After the StopSignals is gone a signal removes a registered temporary and ends the process with
// the signal's default action (the atomic files' behaviour).
TEST(StopSignals, AfterDestructionASignalRemovesTheTemporaryAndKills) {
  const fs::path tmp = temp_file("meridian-stop-after");
  const int status = in_child([&tmp] {
    { const StopSignals stop; }
    if (meridian::register_temporary(tmp.string()) < 0) ::_exit(98);
    std::raise(SIGTERM);
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << "wait status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_FALSE(fs::exists(tmp));
  fs::remove(tmp);
}

// A second signal while a StopSignals lives ends the process too, after removing the temporaries.
TEST(StopSignals, ASecondSignalRemovesTheTemporaryAndKills) {
  const fs::path tmp = temp_file("meridian-stop-second");
  const int status = in_child([&tmp] {
    const StopSignals stop;
    if (meridian::register_temporary(tmp.string()) < 0) ::_exit(98);
    std::raise(SIGINT);
    if (!stop.requested() || !fs::exists(tmp)) ::_exit(97);  // the first is only recorded
    std::raise(SIGINT);
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << "wait status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_FALSE(fs::exists(tmp));
  fs::remove(tmp);
}
