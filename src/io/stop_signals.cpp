// The process's one handler of SIGINT, SIGTERM and SIGHUP (io/stop_signals.hpp): it removes the
// registered temporaries of io/atomic_file.hpp and re-raises, unless a StopSignals lives and this
// is its first SIGINT or SIGTERM, which is only recorded.
#include "meridian/io/stop_signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <mutex>

#include "meridian/io/atomic_file.hpp"

namespace meridian::inline io {

namespace {
// Temporaries in flight, for the signal handler: a fixed table of fixed-size paths, so that the
// handler touches no allocator and no lock (unlink(2), rmdir(2), signal(2), raise(3) are
// async-signal-safe; so are lock-free atomics).
constexpr std::size_t kSlots = 32;
constexpr std::size_t kPathBytes = 4096;
struct Slot {
  std::atomic<bool> used{false};  // claimed by a writer (compare-exchange)
  std::atomic<bool> live{false};  // path is complete and the file may exist
  char path[kPathBytes];
};
Slot g_slots[kSlots];

std::atomic<int> g_stoppers{0};     // StopSignals alive
std::atomic<int> g_stop_signal{0};  // the signal they recorded (0: none)
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs lock-free atomics");

void remove_temporaries_and_reraise(int sig) {
  for (Slot& s : g_slots)
    if (s.live.load()) ::unlink(s.path);
  // A registered folder (a private temporary folder) goes once its files are gone: rmdir(2) fails
  // harmlessly on a file or a non-empty folder.
  for (Slot& s : g_slots)
    if (s.live.load()) ::rmdir(s.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);  // blocked while in this handler: delivered, with the default action, on return
}

// Not extern "C": a name of C linkage is global, and the tests define an on_signal of their own.
void on_signal(int sig) {
  if ((sig == SIGINT || sig == SIGTERM) && g_stoppers.load() > 0) {
    int none = 0;
    if (g_stop_signal.compare_exchange_strong(none, sig)) return;  // the first: a request to stop
  }
  remove_temporaries_and_reraise(sig);
}

void install_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      ::sigaction(sig, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = 0;  // no SA_RESTART: a blocked read or poll returns EINTR after a recorded signal
      ::sigaction(sig, &sa, nullptr);
    }
  });
}
}  // namespace

StopSignals::StopSignals() {
  install_handler();
  if (g_stoppers.fetch_add(1) == 0) g_stop_signal.store(0);
}

StopSignals::~StopSignals() { g_stoppers.fetch_sub(1); }

int StopSignals::signal() const { return g_stop_signal.load(); }

int register_temporary(const std::string& path) {
  install_handler();
  if (path.size() >= kPathBytes) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.compare_exchange_strong(expected, true)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].live.store(true);
      return static_cast<int>(i);
    }
  }
  return -1;  // table full: the destructor still removes the file on an exception
}

void unregister_temporary(int slot) {
  if (slot < 0 || slot >= static_cast<int>(kSlots)) return;
  g_slots[slot].live.store(false);
  g_slots[slot].used.store(false);
}

}  // namespace meridian::inline io
