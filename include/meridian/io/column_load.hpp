#pragma once
/// \file column_load.hpp
/// Whole columns of a log in memory, as fast as the storage allows (docs/performance.md).
///
/// Plain text (CSV or whitespace) is read with pread(2) in 256 KiB blocks into a buffer that stays
/// in the core's cache (one copy from the page cache, where a mapping costs a page fault per 4 KiB)
/// and parsed in parallel chunks split at line starts: each chunk's first row comes from the stamps
/// of a uniform time column (checked by the parse) or else from newlines counted first, so every
/// column is allocated once at its exact size and each thread writes its rows in place (8 bytes per
/// value, nothing else per row); numbers are converted by Clinger's exact fast path, else fast_float (the
/// algorithm of std::from_chars in recent C++ libraries: exact, locale-free). A chunk that holds
/// anything but plain rows (a comment or blank line, a field that is not a finite number, a wrong
/// field count, a last line without newline) sends the whole file through the row-by-row reader,
/// which accepts what it accepts and reports the first bad line exactly.
/// Binary and .npy records are read in blocks (pread) and converted column by column; gzip text streams
/// through zlib row by row.

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "meridian/io/column_source.hpp"

namespace meridian::inline io {

struct ColumnLoadOptions {
  std::size_t spare = 0;  ///< extra capacity per column (e.g. 1 for an in-place rate-to-phase integration)
  unsigned threads = 0;   ///< 0 = the hardware's concurrency
  std::function<void(double)> progress;  ///< fraction read (may be empty)
  /// Index (into the requested columns) of a column to check for uniform steps instead of storing
  /// (a time column): every step must equal the first to within 1e-3 of it plus the rounding of
  /// the values (8 ulp of the first); its values are not kept (values[i] stays empty). npos = none.
  std::size_t uniform_column = static_cast<std::size_t>(-1);
};

/// What the uniform check found (ColumnLoadOptions::uniform_column).
struct UniformSteps {
  double first = 0, second = 0, last = 0;              ///< values of the first, second and last rows
  std::size_t bad_row = static_cast<std::size_t>(-1);  ///< 0-based row of the first bad step, or npos
  double bad_prev = 0, bad_value = 0;                  ///< the values around it
};

struct ColumnLoad {
  std::vector<std::vector<double>> values;  ///< one vector per requested column, in request order
  std::size_t rows = 0;
  bool parallel = false;          ///< read by the parallel text path
  bool rows_from_stamps = false;  ///< its rows placed by the uniform column's stamps (no newline count)
  UniformSteps uniform;           ///< when a uniform_column was given
};

/// Reads every row of the requested columns of a freshly opened source (nothing read from it yet).
ColumnLoad load_columns(ColumnSource& source, std::span<const std::size_t> cols, const ColumnLoadOptions& options = {});

}  // namespace meridian::inline io
