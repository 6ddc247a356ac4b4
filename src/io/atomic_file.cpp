#include "meridian/io/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "meridian/core/error.hpp"

namespace meridian::inline io {

namespace {
OutputGroup* g_group = nullptr;
}  // namespace

OutputGroup::OutputGroup() {
  if (g_group) throw Error("internal: an output group is already open");
  g_group = this;
}

OutputGroup::~OutputGroup() {
  for (const Pending& p : pending_) {
    ::unlink(p.tmp.c_str());
    unregister_temporary(p.slot);
  }
  g_group = nullptr;
}

OutputGroup* OutputGroup::current() { return g_group; }

void OutputGroup::claim(const std::string& path) {
  std::error_code ec;
  std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (ec) key = path;
  for (const std::string& c : claimed_)
    if (c == key)
      throw Error(
          fmt::format("{}: named as two outputs of one command (each would replace the other); name two files", path));
  claimed_.push_back(std::move(key));
}

void OutputGroup::adopt(std::string tmp, std::string path, int slot) {
  pending_.push_back({std::move(tmp), std::move(path), slot});
}

void OutputGroup::commit() {
  while (!pending_.empty()) {
    Pending p = std::move(pending_.front());
    pending_.erase(pending_.begin());
    if (std::rename(p.tmp.c_str(), p.path.c_str()) != 0) {
      const int err = errno;
      ::unlink(p.tmp.c_str());
      unregister_temporary(p.slot);
      throw Error(p.path + ": cannot rename the finished file into place (" + std::strerror(err) + ")");
    }
    unregister_temporary(p.slot);
  }
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (OutputGroup* g = OutputGroup::current()) g->claim(path_);
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  slot_ = register_temporary(tmp_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    const int err = errno;
    unregister_temporary(slot_);
    throw Error(path_ + ": cannot open for writing (" + std::strerror(err) + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
  unregister_temporary(slot_);
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw Error(path_ + ": write failed");
  out_.close();
  if (OutputGroup* g = OutputGroup::current()) {  // renamed with the command's other outputs
    g->adopt(tmp_, path_, slot_);
    committed_ = true;
    slot_ = -1;
    return;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw Error(path_ + ": cannot rename the finished file into place (" + std::strerror(errno) + ")");
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
}

namespace {
constexpr std::size_t kStreamBuffer = std::size_t{4} << 20;

// Writes all n bytes (retrying short writes and EINTR); returns 0 or errno.
int write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return w < 0 ? errno : EIO;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}
}  // namespace

AtomicFileStream::AtomicFileStream(std::string path) : path_(std::move(path)), buffer_(kStreamBuffer) {
  if (OutputGroup* g = OutputGroup::current()) g->claim(path_);
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  slot_ = register_temporary(tmp_);
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int err = errno;
    unregister_temporary(slot_);
    throw Error(path_ + ": cannot open for writing (" + std::strerror(err) + ")");
  }
}

AtomicFileStream::~AtomicFileStream() {
  if (writing_.valid()) writing_.wait();  // the helper must not write after the unlink
  if (!committed_) {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(tmp_.c_str());
  }
  unregister_temporary(slot_);
}

void AtomicFileStream::wait_for_writer() {
  if (!writing_.valid()) return;
  const int err = writing_.get();
  if (err != 0) throw Error(path_ + ": write failed (" + std::strerror(err) + ")");
}

void AtomicFileStream::flush_buffer() {
  wait_for_writer();
  if (used_ == 0) return;
  if (spare_.size() != buffer_.size()) spare_.resize(buffer_.size());
  std::swap(buffer_, spare_);
  const std::size_t n = used_;
  flushed_ += used_;
  used_ = 0;
  writing_ = std::async(std::launch::async, [fd = fd_, p = spare_.data(), n] { return write_all(fd, p, n); });
}

void AtomicFileStream::write(std::string_view text) {
  while (!text.empty()) {
    if (used_ == buffer_.size()) flush_buffer();
    const std::size_t n = std::min(text.size(), buffer_.size() - used_);
    std::memcpy(buffer_.data() + used_, text.data(), n);
    used_ += n;
    text.remove_prefix(n);
  }
}

void AtomicFileStream::commit() {
  flush_buffer();
  wait_for_writer();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw Error(path_ + ": write failed (" + std::strerror(errno) + ")");
  if (OutputGroup* g = OutputGroup::current()) {
    g->adopt(tmp_, path_, slot_);
    committed_ = true;
    slot_ = -1;
    return;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw Error(path_ + ": cannot rename the finished file into place (" + std::strerror(errno) + ")");
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
}

void write_file_atomic(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  f.commit();
}

}  // namespace meridian::inline io
