#pragma once
/// \file read_ahead.hpp
/// A log read on a thread of its own, ahead of the code that uses its samples: a live solve parses
/// text (most of its time) while the solver takes the rows already parsed, so the two share the
/// work of two cores instead of taking turns on one.
///
/// The samples, their order and every error are the LogReader's own: an error is rethrown by
/// next() at its place in the stream, after the samples before it. rows_read() and line() are the
/// reader's as they were when it returned the sample last taken, so a caller that stops early sees
/// what it would have seen reading the log itself. Rows are handed over in blocks (at most 1024),
/// and a block is handed over early whenever the next row is not in the reader's buffer yet
/// (ColumnSource::row_buffered): a slow writer's rows are not held back while the reader waits.
/// Memory is fixed: eight blocks.
///
/// The reader must not be used by anyone else until the read-ahead is destroyed. Destroying it
/// before the end sets `cancel`, which must be in the reader's stop predicate (FollowOptions::stop)
/// so that a wait for input ends at its next step (50 ms) and the thread can be joined.

#include <atomic>
#include <memory>

#include "meridian/io/log.hpp"

namespace meridian::inline io {

class LogReadAhead {
 public:
  LogReadAhead(LogReader& reader, std::shared_ptr<std::atomic<bool>> cancel);
  ~LogReadAhead();
  LogReadAhead(const LogReadAhead&) = delete;
  LogReadAhead& operator=(const LogReadAhead&) = delete;

  /// The reader's next sample; false at its end. Rethrows the reader's error where it came.
  bool next(LogSample& s);
  /// LogReader::rows_read() and line() as after the sample last returned (or at the end or the
  /// error, once next() has reported it).
  long rows_read() const { return rows_read_; }
  long line() const { return line_; }
  /// LogReader::ended_by_wait(), once next() has returned false.
  bool ended_by_wait() const { return ended_by_wait_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long rows_read_ = 0, line_ = 0;
  bool ended_by_wait_ = false;
};

}  // namespace meridian::inline io
