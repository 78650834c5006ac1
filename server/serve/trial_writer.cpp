#include "serve/trial_writer.h"

namespace mcb::serve {

TrialWriter::TrialWriter(JobStore& store, EventLog& log, std::chrono::milliseconds interval,
                         std::size_t batch_size)
    : store_(store), log_(log), interval_(interval), batch_size_(batch_size),
      thread_([this] { Loop(); }) {}

TrialWriter::~TrialWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void TrialWriter::Add(TrialRow row) {
  bool full = false;
  {
    std::lock_guard lock(mutex_);
    pending_.push_back(std::move(row));
    ++added_;
    full = pending_.size() >= batch_size_;
  }
  if (full) wake_.notify_one();
}

void TrialWriter::Flush() {
  std::unique_lock lock(mutex_);
  const std::uint64_t target = added_;
  flush_requested_ = true;
  wake_.notify_one();
  written_cv_.wait(lock, [&] { return written_ >= target; });
}

void TrialWriter::Loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait_for(lock, interval_, [&] {
      return stop_ || flush_requested_ || pending_.size() >= batch_size_;
    });
    flush_requested_ = false;
    std::vector<TrialRow> batch;
    batch.swap(pending_);
    const bool stopping = stop_;
    lock.unlock();
    if (!batch.empty()) {
      std::string error;
      if (!store_.AppendTrials(batch, &error)) {
        // The trials are lost from the store only: a resumed job runs them again.
        log_.Write("store_error", {{"message", error}, {"trials", batch.size()}});
      }
    }
    lock.lock();
    written_ += batch.size();
    written_cv_.notify_all();
    if (stopping && pending_.empty()) return;
  }
}

}  // namespace mcb::serve
