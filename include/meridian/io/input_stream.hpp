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
/// Paths naming a directory, a device or a socket are refused by name (io/input_file.hpp).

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
  double idle_timeout_s = 0;   ///< > 0: end when no new byte came for this long (s)
  std::function<bool()> stop;  ///< polled while waiting (at least every 100 ms): true = end now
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
  /// The first up to n raw bytes (n <= 64 KiB; fewer only if the input is shorter). Valid until
  /// the next read. Only before the first read.
  std::string_view peek(std::size_t n);
  /// True when the input starts with the gzip magic (decided on the first peek or read).
  bool compressed();
  /// Up to n bytes of the (decompressed) content; 0 only at the end. Throws meridian::Error on a
  /// read error, corrupt or truncated gzip data, or data after the last gzip member.
  std::size_t read(char* to, std::size_t n);
  /// True when the descriptor is a regular file (then it may also be read by offset: fd()).
  bool regular_file() const { return regular_; }
  int fd() const { return fd_; }

 private:
  bool fill();  // more raw bytes into raw_; false at the end of the input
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
  int mode_ = -1;  // -1 undecided, 0 plain, 1 gzip
  struct Inflate;
  std::unique_ptr<Inflate> z_;
};

}  // namespace meridian::inline io
