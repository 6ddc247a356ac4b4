// A column source read on a thread of its own (io/read_ahead.hpp): a single-producer,
// single-consumer ring of blocks of rows (the values of the columns asked for and their line),
// handed over by two counters (C++20 atomic wait and notify, a futex on Linux). What makes it pay
// on two cores, where a first version (whole log samples, a mutex and a condition variable per
// block) was slower than one thread:
//  - only the parse runs on the reading thread; the log reader's checks and conversions run with
//    the solver, which is the lighter side;
//  - a side that waits sleeps until kBatch blocks are ready for it, and the other side wakes it
//    only then (or at once for a block handed over early, when the input ran dry, and for the
//    last): one wake-up per kBatch blocks, each costing tens of microseconds on a virtual machine.
#include "meridian/io/read_ahead.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <thread>
#include <utility>
#include <vector>

#include "meridian/core/error.hpp"

namespace meridian::inline io {

namespace {

constexpr std::size_t kBlockRows = 512;
constexpr std::size_t kBlocks = 32;
constexpr std::size_t kBatch = 8;  // blocks a sleeping side waits for (and is woken for)
static_assert(kBatch < kBlocks);

// On cache lines of its own (alignas): the producer's block and the consumer's must not share one.
struct alignas(128) Block {
  std::vector<double> values;  // kBlockRows rows of the columns asked for
  std::vector<long> lines = std::vector<long>(kBlockRows);
  std::size_t n = 0;         // rows filled
  bool last = false;         // the source ended (or failed) after these
  bool early = false;        // handed over before it was full: the input ran dry
  std::exception_ptr error;  // its error, when it failed
  long line = 0;             // the source's line() at the end or the error
  bool ended_by_wait = false;
};

class ReadAheadSource final : public ColumnSource {
 public:
  ReadAheadSource(std::unique_ptr<ColumnSource> source, std::shared_ptr<std::atomic<bool>> cancel)
      : in_(std::move(source)), cancel_(std::move(cancel)) {}
  ~ReadAheadSource() override {
    if (!thread_.joinable()) return;
    cancel_->store(true);
    consumed_.fetch_add(kBlocks, std::memory_order_acq_rel);  // ends a wait for a free block
    consumed_.notify_one();
    thread_.join();
  }
  const std::string& path() const override { return in_->path(); }
  const std::vector<std::string>& columns() const override { return in_->columns(); }
  std::string kind() const override { return in_->kind(); }
  std::string where(long line) const override { return in_->where(line); }
  long line() const override { return line_; }
  bool ended_by_wait() const override { return ended_by_wait_; }

  bool next(std::span<const std::size_t> cols, std::span<double> values) override {
    if (!thread_.joinable()) start(cols);
    if (!std::equal(cols.begin(), cols.end(), cols_.begin(), cols_.end()))
      throw Error(path() + ": internal error: a read-ahead source was asked for other columns");
    for (;;) {
      if (Block* b = current_) {
        if (pos_ < b->n) {
          const double* row = b->values.data() + pos_ * cols_.size();
          std::copy(row, row + cols_.size(), values.begin());
          line_ = b->lines[pos_++];
          return true;
        }
        if (b->last) {  // kept: the producer has finished
          line_ = b->line;
          ended_by_wait_ = b->ended_by_wait;
          if (b->error) std::rethrow_exception(std::exchange(b->error, nullptr));
          return false;
        }
        consumed_.store(++taken_, std::memory_order_release);  // the block goes back
        if (taken_ % kBatch == 0) consumed_.notify_one();
        current_ = nullptr;
      }
      for (std::size_t p = produced_.load(std::memory_order_acquire); p <= taken_;
           p = produced_.load(std::memory_order_acquire))
        produced_.wait(p, std::memory_order_acquire);
      current_ = &ring_[taken_ % kBlocks];
      pos_ = 0;
    }
  }

 private:
  void start(std::span<const std::size_t> cols) {
    cols_.assign(cols.begin(), cols.end());
    for (Block& b : ring_) b.values.resize(kBlockRows * cols_.size());
    thread_ = std::thread([this] { produce(); });
  }

  void produce() {
    const std::size_t m = cols_.size();
    for (std::size_t k = 0;; ++k) {
      // A free block; when the ring is full, sleep until the consumer wakes this side (at every
      // kBatch-th block it gives back) or the destructor does, after setting cancel.
      for (std::size_t c = consumed_.load(std::memory_order_acquire); k - c >= kBlocks && !cancel_->load();
           c = consumed_.load(std::memory_order_acquire))
        consumed_.wait(c, std::memory_order_acquire);
      if (cancel_->load()) return;
      Block& b = ring_[k % kBlocks];
      std::size_t n = 0;  // b.n is set once, when the block is handed over
      b.last = b.early = false;
      b.error = nullptr;
      try {
        while (n < kBlockRows) {
          if (!in_->next(cols_, std::span<double>(b.values.data() + n * m, m))) {
            b.last = true;
            break;
          }
          b.lines[n++] = in_->line();
          if (!in_->row_buffered()) {  // the next row may wait for input: hand these over
            b.early = true;
            break;
          }
        }
      } catch (...) {
        b.error = std::current_exception();
        b.last = true;
      }
      b.n = n;
      if (b.last) {
        b.line = in_->line();
        b.ended_by_wait = in_->ended_by_wait();
      }
      produced_.store(k + 1, std::memory_order_release);
      if (b.last || b.early || (k + 1) % kBatch == 0) produced_.notify_one();
      if (b.last) return;
    }
  }

  std::unique_ptr<ColumnSource> in_;
  std::shared_ptr<std::atomic<bool>> cancel_;
  std::vector<std::size_t> cols_;
  std::array<Block, kBlocks> ring_;
  // Blocks handed over (written by the producer) and given back (by the consumer), each on a cache
  // line of its own.
  alignas(64) std::atomic<std::size_t> produced_{0};
  alignas(64) std::atomic<std::size_t> consumed_{0};
  alignas(64) Block* current_ = nullptr;  // the consumer's block
  std::size_t pos_ = 0, taken_ = 0;       // its next row; blocks taken
  long line_ = 0;
  bool ended_by_wait_ = false;
  std::thread thread_;
};

}  // namespace

std::unique_ptr<ColumnSource> read_ahead(std::unique_ptr<ColumnSource> source,
                                         std::shared_ptr<std::atomic<bool>> cancel) {
  return std::make_unique<ReadAheadSource>(std::move(source), std::move(cancel));
}

}  // namespace meridian::inline io
