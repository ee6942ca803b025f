// The input bag read and the output bag written on threads of their own, so that the session's
// thread only processes. On the 600 s demo session rosbag's per-message work (seeks, reads and
// deserialisation of the input; serialisation, unbuffered writes, seeks and fstats of
// output.bag, ~300k records) was ~40 % of that thread's samples, most of it the writing. Both
// keep the bag's order, hold a bounded number of bytes, and hand what failed on their thread to
// the session's, which reports it as it did when it read and wrote itself.
#pragma once

#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <boost/shared_ptr.hpp>

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace asv_headless {

/// One input message as the reader thread hands it over.
struct ReadMessage {
  ros::Time time;                         // the bag's record time (MessageInstance::getTime)
  int kind = 0;                           // the decoder's; 0: nothing to dispatch, only counted
  boost::shared_ptr<const void> message;  // deserialised, of the type `kind` says (or null)
  std::size_t bytes = 0;                  // serialised size, counted against the queue's bound
};

/// A rosbag::View read on a thread of its own ahead of the consumer, in the view's order.
class BagReadAhead {
 public:
  using Decoder = std::function<ReadMessage(const rosbag::MessageInstance&)>;
  /// Starts reading `view`. `decode` runs on the reader thread: it may only read state that does
  /// not change while this object lives; nor may anyone else use the view or its bag meanwhile.
  /// About `max_bytes` of messages wait at most.
  BagReadAhead(rosbag::View* view, Decoder decode, std::size_t max_bytes);
  /// Stops the reader at its next message and joins it (also while the consumer unwinds).
  ~BagReadAhead();
  BagReadAhead(const BagReadAhead&) = delete;
  BagReadAhead& operator=(const BagReadAhead&) = delete;

  /// The next message; false after the last. What the reader threw (a chunk that cannot be read,
  /// a message that does not deserialise) is rethrown here unchanged, after the messages before.
  bool next(ReadMessage* message);

 private:
  struct Batch {
    std::vector<ReadMessage> messages;
    std::size_t bytes = 0;
  };
  void read();                  // the reader thread
  bool handOver(Batch* batch);  // false: the consumer is gone
  bool takeBatch();             // false: the reader has finished and everything was taken

  rosbag::View* view_;
  Decoder decode_;
  std::size_t max_bytes_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;  // guarded by mutex_, as the four below
  std::size_t queued_bytes_ = 0;
  bool finished_ = false;          // the reader has handed over its last batch
  std::exception_ptr error_;       // what ended the reading early
  std::atomic<bool> stop_{false};  // the consumer is gone (set under mutex_: no lost wake-up)
  Batch current_;                  // the consumer's own, taken from the queue
  std::size_t next_ = 0;           // in current_
  std::thread thread_;             // last: started once the members above are
};

/// rosbag::Bag::write on a thread of its own, in the order of write(); about `max_bytes` of
/// messages wait at most (the caller waits beyond).
class AsyncBagWriter {
 public:
  /// A write that failed on the writer's thread; what(): rosbag's text and errno's, read there.
  struct WriteFailed : std::runtime_error {
    explicit WriteFailed(const std::string& reason) : std::runtime_error(reason) {}
  };

  /// `bag` is open for writing; it is this object's from now on.
  AsyncBagWriter(std::unique_ptr<rosbag::Bag> bag, std::size_t max_bytes);
  /// abandon(): a writer neither closed nor abandoned belongs to a failed run.
  ~AsyncBagWriter();
  AsyncBagWriter(const AsyncBagWriter&) = delete;
  AsyncBagWriter& operator=(const AsyncBagWriter&) = delete;

  /// Queues `msg`, shared and not copied: it must not change any more. Throws what made an
  /// earlier write fail (WriteFailed for rosbag's exceptions) instead.
  template <class M>
  void write(const std::string& topic, const ros::Time& time,
             const boost::shared_ptr<const M>& msg) {
    throwIfFailed();
    batch_.bytes += ros::serialization::serializationLength(*msg) + kOverheadBytes;
    batch_.messages.push_back(std::unique_ptr<Pending>(new Message<M>(topic, time, msg)));
    if (batch_.messages.size() >= kBatchMessages || batch_.bytes >= max_bytes_ / 8) handOver();
  }
  /// Writes everything queued, then closes the bag (its index) on the caller's thread. Throws as
  /// write() for a queued message, and rosbag::BagException for the index.
  void close();
  /// Stops the writer, drops what is queued and releases the bag unclosed: after a failed write,
  /// rosbag's close (and its destructor) would throw again. The file is the caller's to remove.
  void abandon();

 private:
  // One lock and wake-up per batch, not per message (~300k messages in a 600 s session).
  static constexpr std::size_t kBatchMessages = 128;
  static constexpr std::size_t kOverheadBytes = 96;  // topic, time, shared pointer, queue entry

  struct Pending {
    Pending(const std::string& topic, const ros::Time& time) : topic(topic), time(time) {}
    virtual ~Pending() = default;
    virtual void writeTo(rosbag::Bag* bag) const = 0;
    std::string topic;
    ros::Time time;
  };
  template <class M>
  struct Message : Pending {
    Message(const std::string& topic, const ros::Time& time, boost::shared_ptr<const M> m)
        : Pending(topic, time), msg(std::move(m)) {}
    // The same rosbag::Bag::write<M> as a direct write: the same records and connections.
    void writeTo(rosbag::Bag* bag) const override { bag->write(topic, time, *msg); }
    boost::shared_ptr<const M> msg;
  };
  struct Batch {
    std::vector<std::unique_ptr<Pending>> messages;
    std::size_t bytes = 0;
  };

  void handOver();  // batch_ into the queue
  void throwIfFailed();
  void run();                           // the writer thread
  bool writeBatch(const Batch& batch);  // false: a write failed (failure_ set)
  void fail(std::exception_ptr failure);

  std::unique_ptr<rosbag::Bag> bag_;
  std::size_t max_bytes_;
  Batch batch_;  // the caller's, not handed over yet
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;       // guarded by mutex_, as the four below
  std::size_t queued_bytes_ = 0;  // also the batch being written
  bool closing_ = false, stop_ = false;
  std::exception_ptr failure_;
  std::atomic<bool> failed_{false};  // failure_ is set: read without the lock on every write
  std::thread thread_;               // last: started once the members above are
};

}  // namespace asv_headless
