#include "async_bag_io.h"

#include <pthread.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace asv_headless {

namespace {

// Messages per hand-over: one lock and wake-up per batch, not per message (~225k in 600 s).
constexpr std::size_t kReadBatchMessages = 128;
// What a message costs in the queue beyond its serialised bytes (ReadMessage, shared pointer).
constexpr std::size_t kReadOverheadBytes = 64;

// Named for top -H, perf and strace -f (at most 15 characters).
void nameThisThread(const char* name) {
  ::pthread_setname_np(::pthread_self(), name);
}

}  // namespace

// ---- BagReadAhead

BagReadAhead::BagReadAhead(rosbag::View* view, Decoder decode, std::size_t max_bytes)
    : view_(view), decode_(std::move(decode)), max_bytes_(max_bytes), thread_([this] { read(); }) {}

BagReadAhead::~BagReadAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

bool BagReadAhead::next(ReadMessage* message) {
  while (next_ == current_.messages.size())
    if (!takeBatch()) return false;
  *message = std::move(current_.messages[next_++]);
  return true;
}

// Everything rosbag throws while iterating or instantiating (a chunk it cannot read, a message
// that does not deserialise) is kept and handed over after the messages before it, so that the
// consumer sees the bag's messages, then the same exception, as when it read them itself.
void BagReadAhead::read() {
  nameThisThread("bag_read_ahead");
  Batch batch;
  std::exception_ptr error;
  try {
    for (const rosbag::MessageInstance& m : *view_) {
      if (stop_) return;
      batch.messages.push_back(decode_(m));
      batch.bytes += batch.messages.back().bytes + kReadOverheadBytes;
      const bool full =
          batch.messages.size() >= kReadBatchMessages || batch.bytes >= max_bytes_ / 8;
      if (full && !handOver(&batch)) return;
    }
  } catch (...) {
    error = std::current_exception();
  }
  try {
    if (!batch.messages.empty() && !handOver(&batch)) return;
  } catch (...) {  // no memory for the queue's entry: that is the error then
    if (!error) error = std::current_exception();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  error_ = error;
  finished_ = true;
  changed_.notify_all();
}

bool BagReadAhead::handOver(Batch* batch) {
  std::unique_lock<std::mutex> lock(mutex_);
  // An empty queue takes any batch: a message larger than the bound cannot stall the reader.
  changed_.wait(
      lock, [&] { return stop_ || queue_.empty() || queued_bytes_ + batch->bytes <= max_bytes_; });
  if (stop_) return false;
  queued_bytes_ += batch->bytes;
  queue_.push_back(std::move(*batch));
  lock.unlock();
  changed_.notify_all();
  *batch = Batch();
  batch->messages.reserve(kReadBatchMessages);
  return true;
}

bool BagReadAhead::takeBatch() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return !queue_.empty() || finished_; });
  if (queue_.empty()) {
    if (error_) std::rethrow_exception(error_);
    return false;
  }
  current_ = std::move(queue_.front());
  queue_.pop_front();
  queued_bytes_ -= current_.bytes;
  next_ = 0;
  lock.unlock();
  changed_.notify_all();
  return true;
}

// ---- AsyncBagWriter

constexpr std::size_t AsyncBagWriter::kBatchMessages;
constexpr std::size_t AsyncBagWriter::kOverheadBytes;

AsyncBagWriter::AsyncBagWriter(std::unique_ptr<rosbag::Bag> bag, std::size_t max_bytes)
    : bag_(std::move(bag)), max_bytes_(max_bytes), thread_([this] { run(); }) {
  batch_.messages.reserve(kBatchMessages);
}

AsyncBagWriter::~AsyncBagWriter() {
  abandon();
}

void AsyncBagWriter::close() {
  handOver();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
  throwIfFailed();  // a queued message that could not be written
  bag_->close();    // the index; rosbag::BagException when the disk fills here
  bag_.reset();
}

void AsyncBagWriter::abandon() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  queue_.clear();
  batch_ = Batch();
  // Released unclosed on purpose (the process ends soon; its descriptor goes with it).
  bag_.release();
}

void AsyncBagWriter::handOver() {
  if (batch_.messages.empty()) return;
  std::unique_lock<std::mutex> lock(mutex_);
  // Waits while the queue holds its bound; an empty queue takes any batch (a large sweep).
  changed_.wait(lock, [&] {
    return failure_ || queue_.empty() || queued_bytes_ + batch_.bytes <= max_bytes_;
  });
  if (failure_) std::rethrow_exception(failure_);
  queued_bytes_ += batch_.bytes;
  queue_.push_back(std::move(batch_));
  lock.unlock();
  changed_.notify_all();
  batch_ = Batch();
  batch_.messages.reserve(kBatchMessages);
}

void AsyncBagWriter::throwIfFailed() {
  if (!failed_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::rethrow_exception(failure_);
}

// Batches in the order handed over until close() has no more or abandon() stops it; the first
// failure ends it (nothing after a failed record is written: the file is removed anyway).
void AsyncBagWriter::run() {
  nameThisThread("bag_writer");
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return stop_ || closing_ || !queue_.empty(); });
    if (stop_ || queue_.empty()) return;  // abandoned, or closing with everything written
    Batch batch = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    const bool written = writeBatch(batch);
    batch.messages.clear();  // the messages freed outside the lock
    lock.lock();
    queued_bytes_ -= batch.bytes;  // counted until written: the bound holds the batch in hand
    lock.unlock();
    changed_.notify_all();
    if (!written) return;
  }
}

bool AsyncBagWriter::writeBatch(const Batch& batch) {
  try {
    for (const std::unique_ptr<Pending>& m : batch.messages) m->writeTo(bag_.get());
    return true;
  } catch (const rosbag::BagException& e) {
    const int error = errno;  // this thread's: the write that failed (ENOSPC, EFBIG) set it
    fail(std::make_exception_ptr(WriteFailed(std::string(e.what()) + ", " + std::strerror(error))));
  } catch (...) {
    fail(std::current_exception());
  }
  return false;
}

void AsyncBagWriter::fail(std::exception_ptr failure) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    failure_ = std::move(failure);
    failed_ = true;
  }
  changed_.notify_all();  // a caller waiting for room in the queue
}

}  // namespace asv_headless
