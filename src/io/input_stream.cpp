#include "meridian/io/input_stream.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/io/input_file.hpp"

namespace meridian::inline io {

namespace {
constexpr std::size_t kRawBytes = std::size_t{1} << 17;
constexpr std::size_t kMaxPeek = std::size_t{1} << 16;
// Follow mode: the longest sleep or poll between two looks at stop() and the input. 50 ms keeps a
// stop (a signal) and the idle timeout prompt and costs ~20 wake-ups a second while idle.
constexpr double kFollowStepS = 0.05;

// A pipe's buffer raised from 64 KiB to 1 MiB (the default limit for an unprivileged process,
// /proc/sys/fs/pipe-max-size; pipe(7)): a writer that is faster than the reader for a while runs
// ahead instead of blocking, and each read(2) takes up to 1 MiB, so that reader and writer wake
// each other 16 times less often (on a loaded machine every wake-up waits for a core). Failing is
// harmless: the pipe keeps its size.
void widen_pipe(int fd, const struct stat& st) {
#ifdef F_SETPIPE_SZ
  if (S_ISFIFO(st.st_mode)) (void)::fcntl(fd, F_SETPIPE_SZ, 1 << 20);
#else
  (void)fd, (void)st;
#endif
}

double steady_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

struct InputStream::Inflate {
  z_stream s{};
  bool member_done = false;  // inflate returned Z_STREAM_END: the trailer was checked
  std::size_t members = 0;
  ~Inflate() { inflateEnd(&s); }
};

InputStream::InputStream(const std::string& path) : path_(path), raw_(new char[kRawBytes]) {
  if (path == "-") {  // standard input, as everywhere a log path is opened
    path_ = "<stdin>";
    fd_ = 0;
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw Error(fmt::format("{}: cannot read ({})", path_, std::strerror(errno)));
    if (S_ISDIR(st.st_mode)) throw Error(path_ + ": is a directory, not a data file");
    regular_ = S_ISREG(st.st_mode);
    widen_pipe(fd_, st);
    return;
  }
  check_input_path(path);
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(fmt::format("{}: cannot open file for reading ({})", path, std::strerror(errno)));
  own_ = true;
  struct stat st {};
  regular_ = ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode);
  widen_pipe(fd_, st);
}

InputStream::InputStream(int fd, std::string name, bool own)
    : path_(std::move(name)), fd_(fd), own_(own), raw_(new char[kRawBytes]) {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw Error(fmt::format("{}: cannot read ({})", path_, std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw Error(path_ + ": is a directory, not a data file");
  regular_ = S_ISREG(st.st_mode);
  widen_pipe(fd_, st);
}

std::unique_ptr<InputStream> InputStream::standard_input() {
  return std::make_unique<InputStream>(0, "<stdin>", false);
}

InputStream::~InputStream() {
  if (own_ && fd_ >= 0) ::close(fd_);
}

bool InputStream::fill() {
  if (raw_eof_) return false;
  if (raw_begin_ > 0) {  // keep what is unread at the front
    std::memmove(raw_.get(), raw_.get() + raw_begin_, raw_end_ - raw_begin_);
    raw_offset_ += raw_begin_;
    raw_end_ -= raw_begin_;
    raw_begin_ = 0;
  }
  if (raw_end_ == kRawBytes) return true;
  const std::size_t got = read_fd(raw_.get() + raw_end_, kRawBytes - raw_end_);
  if (got == 0) {
    raw_eof_ = true;
    return false;
  }
  raw_end_ += got;
  return true;
}

void InputStream::set_follow(FollowOptions follow) {
  follow_ = std::move(follow);
  last_data_s_ = steady_s();
}

// Follow mode: true while the wait goes on (no stop, and the idle timeout not reached).
bool InputStream::wait_for_data() {
  if (follow_.stop && follow_.stop()) return false;
  return !(follow_.enabled && follow_.idle_timeout_s > 0 && steady_s() - last_data_s_ >= follow_.idle_timeout_s);
}

std::size_t InputStream::read_fd(char* to, std::size_t n) {
  // The next step of a wait: kFollowStepS, or less when the idle timeout comes sooner.
  auto step_ms = [&] {
    double s = kFollowStepS;
    if (follow_.enabled && follow_.idle_timeout_s > 0)
      s = std::min(s, follow_.idle_timeout_s - (steady_s() - last_data_s_));
    return std::max(1, static_cast<int>(s * 1e3 + 0.5));
  };
  // A stop predicate is asked while a pipe is waited on also when not following: a reader on a
  // thread of its own (io/read_ahead.hpp) is ended through it.
  const bool waits = follow_.enabled || follow_.stop;
  for (;;) {
    if (waits && !regular_) {
      // A pipe, FIFO or terminal: a blocked read(2) would neither time out nor see stop() (a
      // handler installed without SA_RESTART interrupts poll with EINTR, and then stop() is asked).
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, step_ms());
      if (r < 0 && errno != EINTR)
        throw Error(fmt::format("{}: cannot wait for input ({})", path_, std::strerror(errno)));
      if (r <= 0) {
        if (!wait_for_data()) {
          waited_out_ = true;
          return 0;
        }
        continue;
      }
      // Readable, hung up (read returns 0: the writer closed it) or in error (read reports it).
    }
    const ssize_t got = ::read(fd_, to, n);
    if (got < 0 && errno == EINTR) {
      if (waits && !wait_for_data()) {
        waited_out_ = true;
        return 0;
      }
      continue;
    }
    if (got < 0 && follow_.enabled && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;  // non-blocking fd
    if (got < 0)
      throw Error(
          fmt::format("{}: read error after byte {} ({})", path_, raw_offset_ + raw_end_, std::strerror(errno)));
    if (got > 0) {
      if (follow_.enabled) last_data_s_ = steady_s();
      return static_cast<std::size_t>(got);
    }
    if (!follow_.enabled || !regular_) return 0;  // the end; of a pipe: its writer closed it
    // The end of a regular file so far: the writer may append more (tail -f).
    if (!wait_for_data()) {
      waited_out_ = true;
      return 0;
    }
    const int ms = step_ms();
    ::poll(nullptr, 0, ms);  // a sleep that a signal cuts short (EINTR: stop() is asked next round)
  }
}

std::string_view InputStream::peek(std::size_t n) {
  if (n > kMaxPeek) n = kMaxPeek;
  // Follow mode: a live source sends a few lines a second, so what has arrived is enough once it
  // holds a whole line (the npy magic has no newline, so a sniff for it still sees it whole).
  auto enough = [&] {
    const std::size_t have = raw_end_ - raw_begin_;
    return have >= n || (follow_.enabled && std::memchr(raw_.get() + raw_begin_, '\n', have) != nullptr);
  };
  while (!enough() && fill()) {
  }
  return {raw_.get() + raw_begin_, std::min(n, raw_end_ - raw_begin_)};
}

void InputStream::decide() {
  if (mode_ >= 0) return;
  const std::string_view head = peek(2);
  mode_ = head == std::string_view("\x1f\x8b", 2) ? 1 : 0;
  if (mode_ == 1) {
    z_ = std::make_unique<Inflate>();
    if (inflateInit2(&z_->s, 16 + MAX_WBITS) != Z_OK)  // 16: gzip wrapper only (zlib.h, inflateInit2)
      throw Error(path_ + ": cannot start the gzip decoder (out of memory?)");
  }
}

bool InputStream::compressed() {
  decide();
  return mode_ == 1;
}

std::size_t InputStream::read(char* to, std::size_t n) {
  decide();
  return mode_ == 1 ? read_gzip(to, n) : read_plain(to, n);
}

std::size_t InputStream::read_plain(char* to, std::size_t n) {
  if (raw_begin_ == raw_end_) {
    if (n >= kRawBytes && !raw_eof_) {  // large reads go straight to the caller's buffer
      raw_offset_ += raw_end_;
      raw_begin_ = raw_end_ = 0;
      const std::size_t got = read_fd(to, n);
      if (got == 0) raw_eof_ = true;
      raw_offset_ += got;
      return got;
    }
    if (!fill()) return 0;
  }
  const std::size_t m = std::min(n, raw_end_ - raw_begin_);
  std::memcpy(to, raw_.get() + raw_begin_, m);
  raw_begin_ += m;
  return m;
}

std::size_t InputStream::read_gzip(char* to, std::size_t n) {
  z_stream& s = z_->s;
  std::size_t out = 0;
  while (out == 0 && n > 0) {
    if (raw_begin_ == raw_end_ && !fill()) {
      if (!z_->member_done && !waited_out_)
        throw Error(fmt::format(
            "{}: the gzip data end after {} bytes before the end of the stream and its trailer (CRC and length): "
            "truncated file?",
            path_, raw_offset_ + raw_end_));
      return 0;
    }
    if (z_->member_done) {
      // RFC 1952 §2.2: a gzip file is a series of members; anything else after a member is not gzip data.
      while (raw_end_ - raw_begin_ < 2 && fill()) {
      }
      if (raw_end_ - raw_begin_ < 2 && waited_out_) return 0;
      const std::string_view head(raw_.get() + raw_begin_, std::min<std::size_t>(2, raw_end_ - raw_begin_));
      if (head.size() < 2 || head != std::string_view("\x1f\x8b", 2))
        throw Error(fmt::format("{}: {} bytes of data that are not gzip after the end of the gzip stream at byte {}",
                                path_, raw_end_ - raw_begin_, raw_offset_ + raw_begin_));
      inflateReset(&s);
      z_->member_done = false;
    }
    s.next_in = reinterpret_cast<Bytef*>(raw_.get() + raw_begin_);
    s.avail_in = static_cast<uInt>(raw_end_ - raw_begin_);
    s.next_out = reinterpret_cast<Bytef*>(to + out);
    s.avail_out = static_cast<uInt>(std::min<std::size_t>(n - out, 1u << 30));
    const uInt in_before = s.avail_in, out_before = s.avail_out;
    const int ret = ::inflate(&s, Z_NO_FLUSH);
    raw_begin_ += in_before - s.avail_in;
    out += out_before - s.avail_out;
    if (ret == Z_STREAM_END) {
      z_->member_done = true;
      ++z_->members;
    } else if (ret == Z_DATA_ERROR || ret == Z_NEED_DICT) {
      throw Error(fmt::format("{}: corrupt gzip data near byte {} ({})", path_, raw_offset_ + raw_begin_,
                              s.msg ? s.msg : "invalid data"));
    } else if (ret == Z_MEM_ERROR) {
      throw Error(path_ + ": out of memory in the gzip decoder");
    } else if (ret != Z_OK && ret != Z_BUF_ERROR) {
      throw Error(fmt::format("{}: gzip decoder error {}", path_, ret));
    }
  }
  return out;
}

}  // namespace meridian::inline io
