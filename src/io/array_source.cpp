// An in-memory table read as a log (io/column_source.hpp open_arrays): the arrays path of Python and
// the library goes through the same LogReader, checks and solvers as a file.
#include <fmt/format.h>

#include <cmath>

#include "meridian/core/error.hpp"
#include "meridian/io/column_source.hpp"

namespace meridian::inline io {

namespace {
class ArraySource final : public ColumnSource {
 public:
  ArraySource(std::string name, std::vector<std::string> columns, std::vector<std::span<const double>> data)
      : name_(std::move(name)), columns_(std::move(columns)), data_(std::move(data)) {
    if (columns_.size() != data_.size())
      throw Error(fmt::format("{}: {} column names for {} arrays", name_, columns_.size(), data_.size()));
    if (data_.empty()) throw Error(fmt::format("{}: no columns", name_));
    for (std::size_t i = 1; i < data_.size(); ++i)
      if (data_[i].size() != data_[0].size())
        throw Error(fmt::format("{}: column '{}' has {} rows, column '{}' {}", name_, columns_[i], data_[i].size(),
                                columns_[0], data_[0].size()));
  }
  const std::string& path() const override { return name_; }
  const std::vector<std::string>& columns() const override { return columns_; }
  std::string kind() const override { return "arrays"; }
  bool next(std::span<const std::size_t> cols, std::span<double> values) override {
    if (row_ >= data_[0].size()) return false;
    ++row_;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const double v = data_[cols[k]][row_ - 1];
      if (!std::isfinite(v)) fail_column(cols[k], "not a finite number");
      values[k] = v;
    }
    return true;
  }
  long line() const override { return static_cast<long>(row_); }
  bool row_buffered() const override { return true; }
  std::string where(long line) const override { return fmt::format("{}: row {}", name_, line); }

 private:
  std::string name_;
  std::vector<std::string> columns_;
  std::vector<std::span<const double>> data_;
  std::size_t row_ = 0;
};
}  // namespace

std::unique_ptr<ColumnSource> open_arrays(std::string name, std::vector<std::string> columns,
                                          std::vector<std::span<const double>> data) {
  return std::make_unique<ArraySource>(std::move(name), std::move(columns), std::move(data));
}

}  // namespace meridian::inline io
