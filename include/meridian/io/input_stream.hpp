#pragma once
/// \file input_stream.hpp
/// One byte reader for a log: a regular file, a pipe (`<(cat log)`) or standard input, opened once.
///
/// The format is sniffed from the reader's own buffer (peek), never by opening the path a second
/// time: a pipe can be read only once, so a second open would lose what the first one buffered
/// (the 4 KiB stdio block). gzip (RFC 1952) is detected by its magic bytes 1f 8b and inflated here
/// with zlib's inflate (not gzread), so that the end of each member is checked: a stream that
/// stops before the deflate end-of-block and the 8-byte trailer (CRC-32, length), as one cut at a
/// sync-flush point does, is an error; so is data after the last member that is not another member
/// (RFC 1952 §2.2 allows members to be concatenated).
///
/// Paths naming a directory, a device or a socket are refused by name (io/input_file.hpp). The path
/// "-" is standard input, named "<stdin>" in messages.
///
/// Follow mode (set_follow): at the end of a regular file the reader sleeps 50 ms and reads again
/// (the file grows by appends); a pipe, FIFO or terminal is waited on with poll(2) in steps of at
/// most 50 ms and ends when its writer closes it. Both end (read returns 0) when idle_timeout_s
/// passed without a new byte or stop() is true; a signal that interrupts a wait (EINTR) only makes
/// the reader ask stop() again. gzip is read in follow mode too (the decoder takes the bytes as
/// they come); a stream ended by the idle timeout or stop() inside a gzip member ends there
/// without the truncation error, as a text line cut by it does (ended_by_wait()).

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace meridian::inline io {

/// Follow mode, for a log still being written (a logger's file, a pipe, a serial port behind
/// `socat`): at the end of what is there, wait for more (poll, no busy-waiting) instead of ending,
/// like `tail -f`. A pipe ends when its writer closes it; a regular file ends only by the idle
/// timeout or the stop predicate.
struct FollowOptions {
  bool enabled = false;
  double idle_timeout_s = 0;  ///< > 0: end when no new byte came for this long (s)
  /// Polled while waiting (at least every 100 ms): true = end now. Also without follow mode, while
  /// a pipe, FIFO or terminal is waited on.
  std::function<bool()> stop;
};

class InputStream {
 public:
  /// Opens path for reading (meridian::Error naming it if that fails or it is not a data file).
  explicit InputStream(const std::string& path);
  /// Reads an open descriptor (e.g. 0 for standard input) named `name` in messages; `own`: close it.
  InputStream(int fd, std::string name, bool own);
  /// Standard input, named "<stdin>".
  static std::unique_ptr<InputStream> standard_input();
  ~InputStream();
  InputStream(const InputStream&) = delete;
  InputStream& operator=(const InputStream&) = delete;

  const std::string& path() const { return path_; }
  /// Follow mode for what is read from now on (before or after a peek).
  void set_follow(FollowOptions follow);
  bool following() const { return follow_.enabled; }
  /// True when the last read returned 0 because follow mode's idle timeout or stop() ended the
  /// wait, not because the input ended (the writer may be in the middle of a line).
  bool ended_by_wait() const { return waited_out_; }
  /// The first up to n raw bytes (n <= 64 KiB; fewer only if the input is shorter). Valid until
  /// the next read. Only before the first read. In follow mode it returns as soon as what has
  /// arrived holds n bytes or a newline (a live source delivers a few lines a second).
  std::string_view peek(std::size_t n);
  /// True when the input starts with the gzip magic (decided on the first peek or read).
  bool compressed();
  /// Hands out the bytes as they are, never inflated (before the first read): raw binary records,
  /// whose first two bytes may happen to be the gzip magic.
  void set_uncompressed() {
    if (mode_ < 0) mode_ = 0;
  }
  /// Up to n bytes of the (decompressed) content; 0 only at the end. Throws meridian::Error on a
  /// read error, corrupt or truncated gzip data, or data after the last gzip member.
  std::size_t read(char* to, std::size_t n);
  /// True when the descriptor is a regular file (then it may also be read by offset: fd()).
  bool regular_file() const { return regular_; }
  int fd() const { return fd_; }

 private:
  bool fill();                                   // more raw bytes into raw_; false at the end of the input
  std::size_t read_fd(char* to, std::size_t n);  // read(2) with the follow-mode wait; 0 at the end
  bool wait_for_data();                          // follow mode: false when the wait ends the input
  std::size_t read_plain(char* to, std::size_t n);
  std::size_t read_gzip(char* to, std::size_t n);
  void decide();

  std::string path_;
  int fd_ = -1;
  bool own_ = false, regular_ = false;
  std::unique_ptr<char[]> raw_;
  std::size_t raw_begin_ = 0, raw_end_ = 0;
  std::size_t raw_offset_ = 0;  // input offset of raw_[0]
  bool raw_eof_ = false;
  FollowOptions follow_;
  bool waited_out_ = false;
  double last_data_s_ = 0;  // steady clock (s) of the last byte that arrived (follow mode)
  int mode_ = -1;           // -1 undecided, 0 plain, 1 gzip
  struct Inflate;
  std::unique_ptr<Inflate> z_;
};

}  // namespace meridian::inline io
