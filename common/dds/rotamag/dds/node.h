#pragma once
// The thin DDS layer every service uses: one participant per process from the project's XML profile,
// domain from ROTAMAG_DOMAIN_ID, typed writers/readers with QoS by role name, the health topic, and
// deletion of every entity on shutdown (so peers unmatch at once).
//
// Roles (profiles in deploy/dds/rotamag_profiles.xml, "rotamag.<role>.writer" / "rotamag.<role>.reader"):
//   command   reliable, volatile, keep-last 16          operator commands, goals, drive control
//   setpoint  reliable, volatile, keep-last 4           field / magnet setpoints
//   stream    best-effort, volatile, keep-last 1        kHz coil commands, 100 Hz state, poses
//   state     reliable, transient-local, keep-last 1    calibration, health, latched status
//   frame     best-effort, volatile, keep-last 2        camera frames (large SHM segment)
// No role uses data-sharing (docs/decisions.md "No data-sharing"). Setpoint, pose and drive-status topics add a
// deadline or a liveliness lease (rotamag/dds/topic_timing.h); readers count their silences on health.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "rotamag/clock/lockstep.h"

namespace rotamag::dds {

// The process clock's present time in ns (rotamag/clock/clock.h): CLOCK_REALTIME on a rig, model time on a
// simulated bench. The source time stamp of every sample.
int64_t nowNs();

// ROTAMAG_CLOCK: "wall" (default) or "sim" (the lock-step simulated clock of rotamag/dds/sim_clock.h).
// Throws std::runtime_error on any other value.
bool simulatedClockFromEnvironment();

// ROTAMAG_DOMAIN_ID (0..232), default 0. Throws std::runtime_error on a malformed value.
int domainFromEnvironment();

// ROTAMAG_DDS_PROFILES, else FASTRTPS_DEFAULT_PROFILES_FILE, else the shipped deploy/dds/rotamag_profiles.xml.
std::string profilesFile();

// ROTAMAG_DDS_PARTICIPANT_PROFILE, else "rotamag.participant" (loopback only). E.g. "rotamag.participant.lab".
std::string participantProfile();

// Topic names of the architecture (docs/topics.md).
namespace topic {
inline constexpr const char* kFieldSetpoint = "rotamag/field/setpoint";
inline constexpr const char* kDriveControl = "rotamag/drive/control";
inline constexpr const char* kCoilCommand = "rotamag/coil/command";
inline constexpr const char* kCoilState = "rotamag/coil/state";
inline constexpr const char* kDriveStatus = "rotamag/drive/status";
inline constexpr const char* kVelocityCommand = "rotamag/device/velocity_command";
inline constexpr const char* kPositionGoal = "rotamag/device/goal";
inline constexpr const char* kPlannerStatus = "rotamag/planner/status";
inline constexpr const char* kGroundTruth = "rotamag/device/ground_truth";
inline constexpr const char* kDevicePose = "rotamag/device/pose";
inline constexpr const char* kCameraFrame = "rotamag/camera/frame";
inline constexpr const char* kCameraCalibration = "rotamag/camera/calibration";
inline constexpr const char* kMagnetSetpoint = "rotamag/magnet/setpoint";
inline constexpr const char* kMagnetCommand = "rotamag/magnet/command";
inline constexpr const char* kMagnetState = "rotamag/magnet/state";
inline constexpr const char* kMagnetDriveStatus = "rotamag/magnet/drive_status";
inline constexpr const char* kMagnetTask = "rotamag/magnet/task";
inline constexpr const char* kMagnetPlannerStatus = "rotamag/magnet/planner_status";
inline constexpr const char* kHealth = "rotamag/health";
inline constexpr const char* kClockTick = "rotamag/clock/tick";
inline constexpr const char* kClockAck = "rotamag/clock/ack";
inline constexpr const char* kOperatorAck = "rotamag/operator/ack";
}  // namespace topic

// Health states on the wire (health.idl).
enum class HealthState : uint8_t { kStarting = 0, kOk = 1, kDegraded = 2, kError = 3, kStopping = 4 };

class Node;

namespace detail {
// Shared between a Node and each Writer/Reader it made: whoever goes first deletes the DDS entity, exactly once,
// under `mutex`. node is null once the entity is deleted (by the Node's destructor or the endpoint's).
struct EndpointLink {
  std::mutex mutex;
  Node* node = nullptr;
  eprosima::fastdds::dds::DataWriter* writer = nullptr;  // one of writer / reader is set
  eprosima::fastdds::dds::DataReader* reader = nullptr;
};
// Samples written (writer) or processed, callback done (reader) on one topic: the lock-step's counts.
struct SampleCount {
  std::string topic;
  bool writer = false;
  bool counted = false;          // lockstep::countedTopic(topic)
  std::atomic<bool> alive{true}; // a reader that is gone is no longer waited for
  std::atomic<uint64_t> n{0};
  uint64_t offset = 0;           // reader: samples of the totals it will never see (Node::awaitCounts only)
  uint64_t delivered = 0;        // reader, lock-step: deferred samples delivered (Node::runDeferred only)
};
// Sets a writer's ownership strength (exclusive-ownership topics only); false if the topic is shared or DDS refused.
bool setOwnershipStrength(eprosima::fastdds::dds::DataWriter* w, uint32_t strength);
}  // namespace detail

// Typed writer. write() stamps header.stamp_ns (if the caller left it 0) and header.seq.
template <class T>
class Writer {
 public:
  Writer(Node& node, eprosima::fastdds::dds::DataWriter* w);
  ~Writer();                         // deletes the DataWriter (peers unmatch) unless the Node already did
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  bool write(T& sample);             // false (and counted on the node's health) if DDS refused the sample
  int matched() const;               // matched readers
  bool waitForMatch(std::chrono::milliseconds timeout, int count = 1) const;
  // Reliable roles: waits until every matched reader has acknowledged every sample written (false on timeout).
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) const;
  uint64_t written() const { return written_.load(); }
  // Exclusive-ownership topics (rotamag/dds/topic_ownership.h): readers hear the alive writer of highest
  // strength. False if the topic is shared or the middleware refused.
  bool setOwnershipStrength(uint32_t strength);

 private:
  Node* node_;
  eprosima::fastdds::dds::DataWriter* writer_;
  std::atomic<uint64_t> seq_{0};
  std::atomic<uint64_t> written_{0};
  std::atomic<bool> warned_{false};
  std::shared_ptr<detail::EndpointLink> link_;
  std::shared_ptr<detail::SampleCount> count_;
};

// Typed reader: a callback on the DDS thread for each valid sample, and the latest sample kept for polling.
template <class T>
class Reader {
 public:
  using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;
  Reader() = default;
  ~Reader();                         // deletes the DataReader (peers unmatch) unless the Node already did
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  std::optional<T> latest() const;
  uint64_t received() const { return received_.load(); }
  int matched() const;
  bool waitForMatch(std::chrono::milliseconds timeout, int count = 1) const;
  // Waits until a sample newer than `after_count` arrives; returns it.
  std::optional<T> waitForSample(std::chrono::milliseconds timeout, uint64_t after_count = 0) const;

 private:
  friend class Node;
  class Listener;
  void deliver(const T& sample, const eprosima::fastdds::dds::SampleInfo& info);  // latest, counters, callback
  Node* node_ = nullptr;
  Callback callback_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::unique_ptr<eprosima::fastdds::dds::DataReaderListener> listener_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<T> latest_;
  std::atomic<uint64_t> received_{0};
  std::shared_ptr<detail::EndpointLink> link_;
  std::shared_ptr<detail::SampleCount> count_;
};

// One per process. Publishes rotamag/health at 1 Hz (and at once on state change or error).
class Node {
 public:
  explicit Node(const std::string& service_name);
  ~Node();  // deletes every entity (writers, readers, topics, participant)
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  template <class PubSubT>
  std::unique_ptr<Writer<typename PubSubT::type>> makeWriter(const std::string& topic_name, const std::string& role);

  template <class PubSubT>
  std::unique_ptr<Reader<typename PubSubT::type>> makeReader(const std::string& topic_name, const std::string& role,
                                                             typename Reader<typename PubSubT::type>::Callback cb = {});

  // Health reporting.
  void setState(HealthState s);
  void count(const std::string& counter, uint64_t n = 1);
  uint64_t counter(const std::string& counter) const;
  void reportError(const std::string& message);   // logs, sets last_error, counts, publishes at once
  void publishHealthNow();                         // synchronous publish on the caller's thread
  HealthState state() const;

  // Simulated clock (ROTAMAG_CLOCK=sim when this node was made): the lossy roles (stream, frame) use their
  // reliable ".lockstep" profiles and every sample on a counted topic is counted.
  bool lockstep() const { return lockstep_; }
  // Samples this node wrote per counted topic (cumulative).
  lockstep::Counts writtenCounts() const;
  // Waits until every live reader of this node has processed what `totals` promise for its topic (samples of
  // lock-step participants). A reader still short after `give_up` of wall time without progress is re-based
  // (those samples cannot arrive: written before it matched); returns how many readers were re-based, -1 if
  // `stop` turned true first.
  int awaitCounts(const lockstep::Counts& totals, std::chrono::nanoseconds give_up, const std::atomic<bool>* stop);
  // A joined lock-step participant defers every counted sample (latest copy, counters, callback) until the clock
  // thread handles the next tick (runDeferred), so the process sees its inputs at tick boundaries only, never
  // in the middle of its own work: runs are deterministic. Off again: what is queued is delivered at once.
  void deferDelivery(bool on);
  bool deferringDelivery() const;
  // Delivers what the tick's `totals` promise to each reader (samples written in earlier ticks), in topic order;
  // a sample beyond that (a peer's write of the present tick that happened to arrive early) waits for the next
  // tick, and one from outside the lock-step (nobody counts it) is delivered one tick late. nullptr: all.
  void runDeferred(const lockstep::Counts* totals = nullptr);

  // True if the sample was written before this Node was made. Operator commands are transient-local (a reader that
  // matches late still gets them, docs/dds.md "Operator commands"): a restarted service must not act on a command
  // that a live writer still keeps from before the restart (a planner resumes only on a new operator command).
  // Source timestamps are the writer host's clock: across hosts this assumes clocks synchronised far better than
  // a service's start-up (NTP's milliseconds).
  bool writtenBeforeStart(const eprosima::fastdds::dds::SampleInfo& info) const;
  // writtenBeforeStart, and if so logged and counted (commands_from_before_start): the reader drops the sample.
  bool dropIfWrittenBeforeStart(const eprosima::fastdds::dds::SampleInfo& info, const char* what);

  const std::string& serviceName() const { return service_; }
  int domain() const { return domain_; }
  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string service_;
  int domain_ = 0;
  bool lockstep_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  int64_t started_ns_ = 0;  // the middleware's clock (source timestamps) when this Node was made
  std::atomic<int64_t> last_write_steady_ns_{0};  // steady clock of the newest write of any Writer (teardown linger)

  eprosima::fastdds::dds::Topic* topicFor(const std::string& name, eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* createWriter(eprosima::fastdds::dds::Topic* t, const std::string& role);
  eprosima::fastdds::dds::DataReader* createReader(eprosima::fastdds::dds::Topic* t, const std::string& role,
                                                   eprosima::fastdds::dds::DataReaderListener* l);
  void healthLoop();
  void teardown();  // deletes everything; safe on a partly constructed Node
  std::shared_ptr<detail::EndpointLink> attach(eprosima::fastdds::dds::DataWriter* w);
  std::shared_ptr<detail::EndpointLink> attach(eprosima::fastdds::dds::DataReader* r);
  void release(detail::EndpointLink& link);  // deletes the link's entity now; caller holds link.mutex
  std::shared_ptr<detail::SampleCount> makeCount(const std::string& topic, bool writer);
  void notifyProcessed();  // a reader finished a callback (wakes awaitCounts)
  void defer(std::shared_ptr<detail::SampleCount> count, std::function<void()> deliver);
  std::mutex& deliveryMutex();  // held while a deferred sample is delivered (a Reader waits for it to go)
  template <class T> friend class Writer;
  template <class T> friend class Reader;
};

// SIGINT/SIGTERM handling: install once in main; loops poll requested() or sleep in waitFor().
namespace shutdown {
void install();
bool requested();
// Sleeps up to `d`; returns true early if shutdown was requested.
bool waitFor(std::chrono::nanoseconds d);
void request();  // e.g. a fatal error path
}  // namespace shutdown

}  // namespace rotamag::dds

#include "rotamag/dds/node_impl.h"
