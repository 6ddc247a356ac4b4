// A log read on a thread of its own (io/read_ahead.hpp): a single-producer, single-consumer ring
// of blocks of samples, each handed over under one mutex (a lock per block, not per row).
#include "meridian/io/read_ahead.hpp"

#include <array>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace meridian::inline io {

namespace {
constexpr std::size_t kBlockRows = 1024;
constexpr std::size_t kBlocks = 8;

struct Item {
  LogSample sample;
  long rows_read = 0, line = 0;  // the reader's, right after it returned this sample
};
// A cache line or two of its own (alignas): the producer's block and the consumer's must not share
// one, or every row would move a line between the two cores (false sharing).
struct alignas(128) Block {
  std::vector<Item> items = std::vector<Item>(kBlockRows);
  std::size_t n = 0;             // items filled
  bool last = false;             // the reader ended (or failed) after these
  std::exception_ptr error;      // its error, when it failed
  long rows_read = 0, line = 0;  // at the end or the error
  bool ended_by_wait = false;
};
}  // namespace

struct LogReadAhead::Impl {
  LogReader& reader;
  std::shared_ptr<std::atomic<bool>> cancel;
  std::array<Block, kBlocks> ring;
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t produced = 0, consumed = 0;  // blocks handed over and given back (under mutex)
  Block* current = nullptr;                // the consumer's block
  std::size_t pos = 0;                     // and its next item
  std::thread thread;

  Impl(LogReader& r, std::shared_ptr<std::atomic<bool>> c) : reader(r), cancel(std::move(c)) {
    thread = std::thread([this] { produce(); });
  }

  void produce() {
    for (std::size_t k = 0;; ++k) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return k - consumed < kBlocks || cancel->load(); });
        if (cancel->load()) return;
      }
      Block& b = ring[k % kBlocks];
      std::size_t n = 0;  // b.n is set once, when the block is handed over
      b.last = false;
      b.error = nullptr;
      try {
        while (n < kBlockRows) {
          Item& it = b.items[n];
          if (!reader.next(it.sample)) {
            b.last = true;
            break;
          }
          ++n;
          it.rows_read = reader.rows_read();
          it.line = reader.line();
          if (!reader.row_buffered()) break;  // the next row may wait for input: hand these over
        }
      } catch (...) {
        b.error = std::current_exception();
        b.last = true;
      }
      b.n = n;
      if (b.last) {
        b.rows_read = reader.rows_read();
        b.line = reader.line();
        b.ended_by_wait = reader.ended_by_wait();
      }
      {
        const std::lock_guard<std::mutex> lock(mutex);
        produced = k + 1;
      }
      changed.notify_all();
      if (b.last) return;
    }
  }

  ~Impl() {
    cancel->store(true);
    {
      const std::lock_guard<std::mutex> lock(mutex);  // the producer waits or sees it next round
    }
    changed.notify_all();
    thread.join();
  }
};

LogReadAhead::LogReadAhead(LogReader& reader, std::shared_ptr<std::atomic<bool>> cancel)
    : impl_(std::make_unique<Impl>(reader, std::move(cancel))) {}

LogReadAhead::~LogReadAhead() = default;

bool LogReadAhead::next(LogSample& s) {
  Impl& I = *impl_;
  for (;;) {
    if (Block* b = I.current) {
      if (I.pos < b->n) {
        const Item& it = b->items[I.pos++];
        s = it.sample;
        rows_read_ = it.rows_read;
        line_ = it.line;
        return true;
      }
      if (b->last) {  // kept: the producer has finished
        rows_read_ = b->rows_read;
        line_ = b->line;
        ended_by_wait_ = b->ended_by_wait;
        if (b->error) std::rethrow_exception(std::exchange(b->error, nullptr));
        return false;
      }
      {
        const std::lock_guard<std::mutex> lock(I.mutex);
        ++I.consumed;
      }
      I.changed.notify_all();
      I.current = nullptr;
    }
    std::unique_lock<std::mutex> lock(I.mutex);
    I.changed.wait(lock, [&] { return I.produced > I.consumed; });
    I.current = &I.ring[I.consumed % kBlocks];
    I.pos = 0;
  }
}

}  // namespace meridian::inline io
