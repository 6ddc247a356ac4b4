#pragma once
/// \file atomic_file.hpp
/// Output files that are never half-written: data go to a temporary file beside the target, which
/// is renamed over the target only when complete (rename(2) is atomic within a file system).
/// The temporary is removed on an exception (destructor) and on SIGINT, SIGTERM and SIGHUP: it is
/// registered in a fixed-size table that an async-signal-safe handler unlinks before re-raising
/// the signal with its default action (the process's one handler of these signals, which also
/// serves io/stop_signals.hpp).

#include <cstdint>
#include <fstream>
#include <future>
#include <string>
#include <string_view>
#include <vector>

namespace meridian::inline io {

class AtomicFile {
 public:
  /// Opens "<path>.tmp.<pid>" for writing; throws meridian::Error if it cannot.
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames onto the target; throws meridian::Error on any I/O failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
  int slot_ = -1;
};

/// Registers a temporary path to be unlinked if SIGINT, SIGTERM or SIGHUP arrives (installs the
/// handlers on first use; a signal that was ignored stays ignored). Returns a slot for
/// unregister_temporary, or -1 if the table (32 entries) is full. A registered path may be a
/// folder: the handler unlinks every registered file, then removes every registered empty folder.
int register_temporary(const std::string& path);
void unregister_temporary(int slot);

/// A streaming atomic writer for large outputs (sample logs, IMU records): bytes go through two
/// 4 MiB buffers straight to write(2) on "<path>.tmp.<pid>" (no iostream), which is renamed over
/// the target by commit(). A full buffer is written by a helper thread while the caller fills the
/// other (double buffering: the kernel's copy, ~40 % of the time of a log, overlaps the
/// formatting). Memory is the two buffers, whatever the length of the record; an exception, a
/// destructor without commit() or SIGINT/SIGTERM/SIGHUP (register_temporary) removes the
/// temporary, so an interrupted run leaves no half file.
class AtomicFileStream {
 public:
  /// Opens "<path>.tmp.<pid>" for writing; throws meridian::Error naming path if it cannot.
  explicit AtomicFileStream(std::string path);
  AtomicFileStream(const AtomicFileStream&) = delete;
  AtomicFileStream& operator=(const AtomicFileStream&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFileStream();

  void write(std::string_view text);
  /// At least n writable bytes at the returned pointer (n <= 4 MiB); hand back the end of what
  /// was written with advance(). For formatting numbers in place (io/number_text.hpp).
  char* reserve(std::size_t n) {
    if (buffer_.size() - used_ < n) flush_buffer();
    return buffer_.data() + used_;
  }
  void advance(const char* end) { used_ = static_cast<std::size_t>(end - buffer_.data()); }
  /// Writes what is buffered, closes and renames onto the target; throws meridian::Error naming
  /// the path on any I/O failure (the temporary is then removed).
  void commit();
  /// Bytes handed to the stream so far.
  std::uint64_t bytes() const { return flushed_ + used_; }
  const std::string& path() const { return path_; }

 private:
  void flush_buffer();
  void wait_for_writer();
  std::string path_, tmp_;
  std::vector<char> buffer_, spare_;  // filling, being written
  std::future<int> writing_;          // errno of the spare's write (0: written)
  std::size_t used_ = 0;
  std::uint64_t flushed_ = 0;
  int fd_ = -1;
  bool committed_ = false;
  int slot_ = -1;
};

/// The outputs of one command, committed together or not at all (docs/reliability.md): while a
/// group is open, commit() of an AtomicFile or AtomicFileStream finishes and closes its temporary
/// but leaves the rename to the group's commit(); a group destroyed without commit() removes every
/// temporary it holds (an exception, a later output that fails). A path opened twice for output
/// while the group is open is an error (both would write one temporary). One group at a time
/// (per process); without a group (the library, Python) each file is renamed by its own commit().
class OutputGroup {
 public:
  OutputGroup();
  ~OutputGroup();
  OutputGroup(const OutputGroup&) = delete;
  OutputGroup& operator=(const OutputGroup&) = delete;
  /// Renames every finished temporary onto its target, in the order they were finished.
  void commit();

  // For AtomicFile / AtomicFileStream.
  static OutputGroup* current();
  void claim(const std::string& path);  // throws if the path was opened before in this group
  void adopt(std::string tmp, std::string path, int slot);

 private:
  struct Pending {
    std::string tmp, path;
    int slot;
  };
  std::vector<Pending> pending_;
  std::vector<std::string> claimed_;
};

/// Writes a whole file atomically.
void write_file_atomic(const std::string& path, std::string_view content);

}  // namespace meridian::inline io
