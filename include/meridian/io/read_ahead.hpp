#pragma once
/// \file read_ahead.hpp
/// A column source read on a thread of its own, ahead of the code that uses its rows: a live solve
/// of a text log parses numbers (most of its work) on one core while the log reader and the solver
/// take the rows already parsed on another, so the two share the work instead of taking turns.
///
/// The rows, their values, their line numbers and every error are the source's own, in the same
/// order: an error is rethrown by next() at its place in the stream, after the rows before it, and
/// line() and ended_by_wait() are what the source said at that point. Rows are handed over in
/// blocks of at most 512, and a block is handed over early whenever the next row is not in the
/// source's buffer yet (ColumnSource::row_buffered), so that a slow writer's rows are not held
/// back while the reader waits. Memory is fixed: 32 blocks of the columns asked for.
///
/// next() must be called with the same columns every time (the thread starts at the first call,
/// reading those). Destroying the source before the end sets `cancel`, which must be in the
/// source's stop predicate (FollowOptions::stop), so that a wait for input ends at its next step
/// (at most 100 ms) and the thread can be joined.

#include <atomic>
#include <memory>

#include "meridian/io/column_source.hpp"

namespace meridian::inline io {

std::unique_ptr<ColumnSource> read_ahead(std::unique_ptr<ColumnSource> source,
                                         std::shared_ptr<std::atomic<bool>> cancel);

}  // namespace meridian::inline io
