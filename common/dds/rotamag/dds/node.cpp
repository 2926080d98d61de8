// Node: one DomainParticipant per process from the project's XML profile, endpoints by role, health publisher.
#include <mutex>

#include "rotamag/dds/node.h"
#include "rotamag/msg/all_type_objects.h"
#include "rotamag/clock/clock.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <spdlog/spdlog.h>

#include "rotamag/dds/security.h"
#include "rotamag/dds/topic_ownership.h"
#include "rotamag/dds/topic_timing.h"
#include "rotamag/msg/health.h"
#include "rotamag/msg/healthPubSubTypes.h"

namespace rotamag::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kRoles[] = {"command", "setpoint", "stream", "state", "frame", "clock"};
constexpr std::size_t kMaxCounters = 32;        // health.idl: sequence<Counter, 32>
constexpr std::size_t kCounterNameBound = 48;   // string<48>
constexpr std::size_t kServiceBound = 48;       // string<48>
constexpr std::size_t kLastErrorBound = 256;    // string<256>
constexpr auto kHealthPeriod = std::chrono::seconds(1);
constexpr auto kLastWordLinger = std::chrono::milliseconds(100);

const char* envOrNull(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

void checkRole(const std::string& role) {
  for (const char* r : kRoles) {
    if (role == r) return;
  }
  throw std::invalid_argument("unknown DDS QoS role '" + role +
                              "' (expected one of: command, setpoint, stream, state, frame, clock)");
}

std::string bounded(const std::string& s, std::size_t bound) { return s.size() <= bound ? s : s.substr(0, bound); }

eprosima::fastrtps::Duration_t durationOf(std::chrono::nanoseconds d) {
  const int64_t ns = d.count();
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000));
}

// Loads each profiles file once per process (Fast DDS keeps the parsed profiles globally).
void loadProfilesOnce(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file) != 0) return;
  if (!std::ifstream(file).good()) {
    throw std::runtime_error("DDS profiles file '" + file +
                             "' cannot be read (set ROTAMAG_DDS_PROFILES to the path of rotamag_profiles.xml)");
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS profiles file '" + file + "' failed to load (malformed Fast DDS XML, see log)");
  }
  loaded.insert(file);
}

}  // namespace

// ---------------------------------------------------------------- free functions

int64_t nowNs() { return rotamag::processClock().nowNs(); }

bool simulatedClockFromEnvironment() {
  const char* v = envOrNull("ROTAMAG_CLOCK");
  if (v == nullptr || std::string(v) == "wall") return false;
  if (std::string(v) == "sim") return true;
  throw std::runtime_error(std::string("ROTAMAG_CLOCK='") + v + "' is not a clock (expected 'wall' or 'sim')");
}

int domainFromEnvironment() {
  const char* v = envOrNull("ROTAMAG_DOMAIN_ID");
  if (v == nullptr) return 0;
  // 232 is the largest domain whose RTPS well-known ports (7400 + 250 * domain + offsets) fit in 16 bits.
  const std::string text(v);
  const bool digits = std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  long value = -1;
  if (digits && text.size() <= 3) value = std::strtol(text.c_str(), nullptr, 10);
  if (!digits || value < 0 || value > 232) {
    throw std::runtime_error("ROTAMAG_DOMAIN_ID='" + text + "' is not a valid DDS domain id (expected an integer 0..232)");
  }
  return static_cast<int>(value);
}

std::string profilesFile() {
  if (const char* v = envOrNull("ROTAMAG_DDS_PROFILES")) return v;
  if (const char* v = envOrNull("FASTRTPS_DEFAULT_PROFILES_FILE")) return v;
  return std::string(ROTAMAG_SOURCE_DIR) + "/deploy/dds/rotamag_profiles.xml";
}

std::string participantProfile() {
  if (const char* v = envOrNull("ROTAMAG_DDS_PARTICIPANT_PROFILE")) return v;
  return "rotamag.participant";
}

namespace {
// Fast DDS statistics on demand (docs/dds.md "Statistics"): ROTAMAG_DDS_STATISTICS=1 turns on the statistics
// DataWriters `rotamag stats` reads; a ';'-list of Fast DDS aliases (HISTORY_LATENCY_TOPIC, ...) chooses others.
// Unset, empty or 0: none (the default; each enabled topic costs a write per sample sent or received).
std::string statisticsTopics() {
  static const std::set<std::string> known = {
      "HISTORY_LATENCY_TOPIC", "NETWORK_LATENCY_TOPIC", "PUBLICATION_THROUGHPUT_TOPIC", "SUBSCRIPTION_THROUGHPUT_TOPIC",
      "RTPS_SENT_TOPIC", "RTPS_LOST_TOPIC", "RESENT_DATAS_TOPIC", "HEARTBEAT_COUNT_TOPIC", "ACKNACK_COUNT_TOPIC",
      "NACKFRAG_COUNT_TOPIC", "GAP_COUNT_TOPIC", "DATA_COUNT_TOPIC", "PDP_PACKETS_TOPIC", "EDP_PACKETS_TOPIC",
      "DISCOVERY_TOPIC", "SAMPLE_DATAS_TOPIC", "PHYSICAL_DATA_TOPIC"};
  const char* v = envOrNull("ROTAMAG_DDS_STATISTICS");
  if (v == nullptr || std::string(v).empty() || std::string(v) == "0") return "";
  if (std::string(v) == "1")
    return "HISTORY_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;SUBSCRIPTION_THROUGHPUT_TOPIC;DATA_COUNT_TOPIC;"
           "RESENT_DATAS_TOPIC;GAP_COUNT_TOPIC";
  std::string list(v);
  for (size_t start = 0; start <= list.size();) {
    const size_t end = std::min(list.find(';', start), list.size());
    const std::string alias = list.substr(start, end - start);
    if (!alias.empty() && known.count(alias) == 0)
      throw std::runtime_error("ROTAMAG_DDS_STATISTICS: unknown Fast DDS statistics topic '" + alias +
                               "' (expected 1, 0 or a ';'-list of aliases such as HISTORY_LATENCY_TOPIC)");
    start = end + 1;
  }
  return list;
}
}  // namespace

// ---------------------------------------------------------------- Node

struct Node::Impl {
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;

  std::mutex entities_mutex;  // topics, links (never held while deleting an endpoint)
  std::map<std::string, fdds::Topic*> topics;
  std::vector<std::shared_ptr<detail::EndpointLink>> links;

  mutable std::mutex health_mutex;  // everything below up to the thread
  std::map<std::string, uint64_t> counters;
  HealthState state = HealthState::kStarting;
  uint64_t error_count = 0;
  std::string last_error;
  bool publish_pending = false;
  bool stop = false;
  std::condition_variable health_cv;

  std::mutex health_write_mutex;  // one health write at a time; guards health_sample
  rotamag::msg::Health health_sample;
  std::unique_ptr<Writer<rotamag::msg::Health>> health_writer;
  fdds::DataWriter* health_dw = nullptr;
  std::thread health_thread;

  mutable std::mutex count_mutex;  // the registry below; offsets of reader counts
  std::vector<std::shared_ptr<detail::SampleCount>> counts;
  std::condition_variable processed_cv;
  std::atomic<int> count_waiters{0};

  std::atomic<bool> deferring{false};
  std::mutex defer_mutex;  // the queue
  std::vector<std::pair<std::shared_ptr<detail::SampleCount>, std::function<void()>>> deferred;
  std::vector<char> deferred_held;  // parallel to deferred: held back at the previous tick already
  std::mutex delivery_mutex;

  std::unique_ptr<fdds::DomainParticipantListener> security_listener;  // secure profile only (rotamag/dds/security.h)
};

Node::Node(const std::string& service_name) : impl_(std::make_unique<Impl>()), service_(service_name) {
  if (service_.empty()) throw std::invalid_argument("Node: service name must not be empty");
  {
    eprosima::fastrtps::rtps::Time_t now;
    eprosima::fastrtps::rtps::Time_t::now(now);
    started_ns_ = now.to_ns();
  }
  domain_ = domainFromEnvironment();
  lockstep_ = simulatedClockFromEnvironment();
  const std::string file = profilesFile();
  const std::string profile = participantProfile();
  loadProfilesOnce(file);
  // The TypeObjects of every IDL file in every process, not only of the types this process uses: Fast DDS 2.9
  // crashes while discovering a remote endpoint whose type has a sequence of a nested struct (PositionGoal's
  // waypoints, Health's counters) when that type's TypeObject is not registered locally (eProsima/Fast-DDS #3296).
  rotamag::msg::registerAllTypeObjects();

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DDS participant profile '" + profile + "' not found in '" + file + "'");
  }
  qos.name(service_);
  // TypeLookup server: answers `rotamag echo`/`hz` for the types nested in a topic type (docs/dds.md "Type lookup").
  qos.wire_protocol().builtin.typelookup_config.use_server = true;
  // DDS-Security (docs/security.md): this service's certificate and signed documents; rejected peers logged, counted.
  std::string identity;
  if (securityEnabled(qos)) {
    identity = securityIdentity(service_);
    addSecurityFiles(qos, identity);
    impl_->security_listener = makeSecurityListener(service_, [this] { count("security_rejected_participants"); });
  }
  const std::string statistics = statisticsTopics();
  if (!statistics.empty()) qos.properties().properties().emplace_back("fastdds.statistics", statistics);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_), qos,
                                             impl_->security_listener.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant '" + service_ + "' on domain " + std::to_string(domain_) +
                             " with profile '" + profile + "'");
  }
  try {
    impl_->publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT, nullptr, fdds::StatusMask::none());
    impl_->subscriber =
        participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT, nullptr, fdds::StatusMask::none());
    if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
      throw std::runtime_error("cannot create DDS publisher/subscriber for '" + service_ + "'");
    }
    impl_->health_sample.service(bounded(service_, kServiceBound));
    impl_->health_sample.pid(static_cast<uint32_t>(::getpid()));
    impl_->health_dw = createWriter(
        topicFor(topic::kHealth, fdds::TypeSupport(new rotamag::msg::HealthPubSubType())), "state");
    impl_->health_writer = std::make_unique<Writer<rotamag::msg::Health>>(*this, impl_->health_dw);
  } catch (...) {
    teardown();
    throw;
  }
  impl_->health_thread = std::thread([this] { healthLoop(); });
  spdlog::info("[{}] DDS participant up: domain {}, profile '{}' from {}{}", service_, domain_, profile, file,
               identity.empty() ? "" : ", DDS-Security identity '" + identity + "'");
}

Node::~Node() { teardown(); }

void Node::healthLoop() {
  std::unique_lock<std::mutex> lock(impl_->health_mutex);
  while (!impl_->stop) {
    impl_->health_cv.wait_for(lock, kHealthPeriod, [this] { return impl_->stop || impl_->publish_pending; });
    if (impl_->stop) break;
    impl_->publish_pending = false;
    lock.unlock();
    publishHealthNow();
    lock.lock();
  }
}

void Node::teardown() {
  if (impl_->health_thread.joinable()) {
    {
      std::lock_guard<std::mutex> lock(impl_->health_mutex);
      impl_->stop = true;
    }
    impl_->health_cv.notify_all();
    impl_->health_thread.join();
  }
  if (impl_->health_writer) {
    {
      std::lock_guard<std::mutex> lock(impl_->health_mutex);
      impl_->state = HealthState::kStopping;
    }
    publishHealthNow();
    // Give the final "stopping" sample a moment to be acknowledged before the writer disappears.
    impl_->health_dw->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 200000000));
    impl_->health_writer.reset();
  }
  // The last word of a service (a drive's final zero command) reaches its readers: a best-effort sample over SHM
  // lives in the writer's buffers, which deleting the writer frees - before a reader on a busy machine has taken
  // it, the sample is gone (seen once in the suite: a motor drive's final disabled command, after data-sharing was
  // turned off). Linger until kLastWordLinger has passed since the newest write.
  const int64_t last = last_write_steady_ns_.load();
  if (last > 0) {
    const auto since = std::chrono::steady_clock::now().time_since_epoch() - std::chrono::nanoseconds(last);
    if (since < kLastWordLinger) std::this_thread::sleep_for(kLastWordLinger - since);
  }
  std::vector<std::shared_ptr<detail::EndpointLink>> links;
  {
    std::lock_guard<std::mutex> lock(impl_->entities_mutex);
    links.swap(impl_->links);
  }
  for (auto& link : links) {
    std::lock_guard<std::mutex> lock(link->mutex);
    if (link->node != nullptr) release(*link);
  }
  if (participant_ == nullptr) return;
  {
    std::lock_guard<std::mutex> lock(impl_->entities_mutex);
    for (auto& [name, t] : impl_->topics) participant_->delete_topic(t);
    impl_->topics.clear();
  }
  if (impl_->publisher != nullptr) participant_->delete_publisher(impl_->publisher);
  if (impl_->subscriber != nullptr) participant_->delete_subscriber(impl_->subscriber);
  impl_->publisher = nullptr;
  impl_->subscriber = nullptr;
  participant_->delete_contained_entities();
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("[{}] DDS participant could not be deleted cleanly", service_);
  }
  participant_ = nullptr;
}

fdds::Topic* Node::topicFor(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(impl_->entities_mutex);
  const std::string type_name = type.get_type_name();
  auto it = impl_->topics.find(name);
  if (it != impl_->topics.end()) {
    if (it->second->get_type_name() != type_name) {
      throw std::invalid_argument("topic '" + name + "' already has type '" + it->second->get_type_name() +
                                  "', not '" + type_name + "'");
    }
    return it->second;
  }
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register DDS type '" + type_name + "'");
  }
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("cannot create DDS topic '" + name + "' of type '" + type_name + "'");
  impl_->topics.emplace(name, t);
  return t;
}

fdds::DataWriter* Node::createWriter(fdds::Topic* t, const std::string& role) {
  checkRole(role);
  const bool lossy = role == "stream" || role == "frame";
  const std::string profile = "rotamag." + role + (lockstep_ && lossy ? ".lockstep" : "") + ".writer";
  fdds::DataWriterQos qos;
  if (impl_->publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DataWriter profile '" + profile + "' is missing from " + profilesFile());
  }
  // Offered always, on either clock (rotamag/dds/topic_timing.h: the RxO rule).
  const TopicTiming timing = topicTiming(t->get_name());
  if (timing.deadline.count() > 0) qos.deadline().period = durationOf(timing.deadline);
  if (exclusiveOwnership(t->get_name())) {  // strength 0 until the writer sets one (Writer::setOwnershipStrength)
    qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
    qos.ownership_strength().value = 0;
  }
  if (timing.liveliness_lease.count() > 0) {
    qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = durationOf(timing.liveliness_lease);
  }
  fdds::DataWriter* w = impl_->publisher->create_datawriter(t, qos, nullptr, fdds::StatusMask::none());
  if (w == nullptr) {
    throw std::runtime_error("cannot create DataWriter on '" + t->get_name() + "' with profile '" + profile +
                             "' (missing from " + profilesFile() + " or inconsistent QoS)");
  }
  return w;
}

fdds::DataReader* Node::createReader(fdds::Topic* t, const std::string& role, fdds::DataReaderListener* l) {
  checkRole(role);
  const bool lossy = role == "stream" || role == "frame";
  const std::string profile = "rotamag." + role + (lockstep_ && lossy ? ".lockstep" : "") + ".reader";
  fdds::DataReaderQos qos;
  if (impl_->subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("DataReader profile '" + profile + "' is missing from " + profilesFile());
  }
  fdds::StatusMask mask = fdds::StatusMask::data_available() << fdds::StatusMask::requested_incompatible_qos();
  if (exclusiveOwnership(t->get_name())) qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  // Requested on the wall clock only: lock-step peers pause by design (rotamag/dds/topic_timing.h).
  const TopicTiming timing = topicTiming(t->get_name());
  if (!lockstep_ && timing.deadline.count() > 0) {
    qos.deadline().period = durationOf(timing.deadline);
    mask << fdds::StatusMask::requested_deadline_missed();
  }
  if (!lockstep_ && timing.liveliness_lease.count() > 0) {
    qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = durationOf(timing.liveliness_lease);
    mask << fdds::StatusMask::liveliness_changed();
  }
  fdds::DataReader* r = impl_->subscriber->create_datareader(t, qos, l, mask);
  if (r == nullptr) {
    throw std::runtime_error("cannot create DataReader on '" + t->get_name() + "' with profile '" + profile +
                             "' (missing from " + profilesFile() + " or inconsistent QoS)");
  }
  return r;
}

std::shared_ptr<detail::EndpointLink> Node::attach(fdds::DataWriter* w) {
  auto link = std::make_shared<detail::EndpointLink>();
  link->node = this;
  link->writer = w;
  std::lock_guard<std::mutex> lock(impl_->entities_mutex);
  // Forget links whose endpoint is gone (only this list still holds them).
  impl_->links.erase(std::remove_if(impl_->links.begin(), impl_->links.end(),
                                    [](const auto& l) { return l.use_count() == 1; }),
                     impl_->links.end());
  impl_->links.push_back(link);
  return link;
}

std::shared_ptr<detail::EndpointLink> Node::attach(fdds::DataReader* r) {
  auto link = std::make_shared<detail::EndpointLink>();
  link->node = this;
  link->reader = r;
  std::lock_guard<std::mutex> lock(impl_->entities_mutex);
  impl_->links.erase(std::remove_if(impl_->links.begin(), impl_->links.end(),
                                    [](const auto& l) { return l.use_count() == 1; }),
                     impl_->links.end());
  impl_->links.push_back(link);
  return link;
}

void Node::release(detail::EndpointLink& link) {
  if (link.writer != nullptr && impl_->publisher->delete_datawriter(link.writer) != ReturnCode_t::RETCODE_OK) {
    spdlog::error("[{}] DataWriter could not be deleted", service_);
  }
  if (link.reader != nullptr) {
    link.reader->set_listener(nullptr);
    if (impl_->subscriber->delete_datareader(link.reader) != ReturnCode_t::RETCODE_OK) {
      spdlog::error("[{}] DataReader could not be deleted", service_);
    }
  }
  link.writer = nullptr;
  link.reader = nullptr;
  link.node = nullptr;
}

// ---------------------------------------------------------------- lock-step counts

std::shared_ptr<detail::SampleCount> Node::makeCount(const std::string& topic, bool writer) {
  auto c = std::make_shared<detail::SampleCount>();
  c->topic = topic;
  c->writer = writer;
  c->counted = lockstep::countedTopic(topic);
  std::lock_guard<std::mutex> lock(impl_->count_mutex);
  // A dead reader's count is dropped; a writer's stays (what it wrote was written).
  impl_->counts.erase(std::remove_if(impl_->counts.begin(), impl_->counts.end(),
                                     [](const auto& k) { return !k->writer && !k->alive.load(); }),
                      impl_->counts.end());
  impl_->counts.push_back(c);
  return c;
}

void Node::notifyProcessed() {
  if (impl_->count_waiters.load() == 0) return;
  { std::lock_guard<std::mutex> lock(impl_->count_mutex); }
  impl_->processed_cv.notify_all();
}

void Node::defer(std::shared_ptr<detail::SampleCount> count, std::function<void()> deliver) {
  {
    std::lock_guard<std::mutex> lock(impl_->defer_mutex);
    impl_->deferred.emplace_back(count, std::move(deliver));
    if (impl_->deferred_held.size() < impl_->deferred.size()) impl_->deferred_held.resize(impl_->deferred.size(), 0);
  }
  count->n.fetch_add(1);
  notifyProcessed();
}

void Node::deferDelivery(bool on) {
  if (on) {
    // What was delivered at once before this counts as delivered.
    std::lock_guard<std::mutex> lock(impl_->count_mutex);
    for (const auto& c : impl_->counts)
      if (!c->writer) c->delivered = c->n.load();
  }
  impl_->deferring.store(on);
  if (!on) runDeferred();
}

bool Node::deferringDelivery() const { return impl_->deferring.load(); }

std::mutex& Node::deliveryMutex() { return impl_->delivery_mutex; }

void Node::runDeferred(const lockstep::Counts* totals) {
  std::vector<std::pair<std::shared_ptr<detail::SampleCount>, std::function<void()>>> batch;
  std::vector<char> held_before;
  {
    std::lock_guard<std::mutex> lock(impl_->defer_mutex);
    batch.swap(impl_->deferred);
    held_before.swap(impl_->deferred_held);
  }
  held_before.resize(batch.size(), 0);
  // Which entries go now: per reader, in arrival order, up to what the totals promise (or held once already).
  std::vector<char> go(batch.size(), 0);
  {
    std::lock_guard<std::mutex> count_lock(impl_->count_mutex);  // offsets
    std::map<const detail::SampleCount*, bool> stopped;          // a reader whose next sample waits
    std::map<const detail::SampleCount*, uint64_t> planned;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const detail::SampleCount* c = batch[i].first.get();
      if (stopped[c]) continue;
      uint64_t due = UINT64_MAX;
      if (totals != nullptr) {
        auto it = totals->find(c->topic);
        const uint64_t total = it == totals->end() ? 0 : it->second;
        due = total > c->offset ? total - c->offset : 0;
      }
      if (c->delivered + planned[c] < due || held_before[i]) {
        go[i] = 1;
        ++planned[c];
      } else {
        stopped[c] = true;
      }
    }
  }
  std::vector<std::pair<std::shared_ptr<detail::SampleCount>, std::function<void()>>> now, later;
  std::vector<char> later_held;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (go[i]) {
      now.push_back(std::move(batch[i]));
    } else {
      later.push_back(std::move(batch[i]));
      later_held.push_back(1);
    }
  }
  if (!later.empty()) {
    std::lock_guard<std::mutex> lock(impl_->defer_mutex);
    // Whatever arrived meanwhile goes after the held ones (arrival order per reader is kept).
    later.insert(later.end(), std::make_move_iterator(impl_->deferred.begin()),
                 std::make_move_iterator(impl_->deferred.end()));
    later_held.resize(later.size(), 0);
    impl_->deferred.swap(later);
    impl_->deferred_held.swap(later_held);
  }
  // One order whatever the order of arrival across topics: by topic, then as they came.
  std::stable_sort(now.begin(), now.end(), [](const auto& a, const auto& b) { return a.first->topic < b.first->topic; });
  std::lock_guard<std::mutex> lock(impl_->delivery_mutex);
  for (auto& [count, deliver] : now) {
    ++count->delivered;
    if (count->alive.load()) deliver();
  }
}

lockstep::Counts Node::writtenCounts() const {
  lockstep::Counts out;
  std::lock_guard<std::mutex> lock(impl_->count_mutex);
  for (const auto& c : impl_->counts)
    if (c->writer && c->counted) out[c->topic] += c->n.load();
  return out;
}

int Node::awaitCounts(const lockstep::Counts& totals, std::chrono::nanoseconds give_up,
                      const std::atomic<bool>* stop) {
  std::unique_lock<std::mutex> lock(impl_->count_mutex);
  impl_->count_waiters.fetch_add(1);
  uint64_t last_missing = UINT64_MAX;
  auto progress_at = std::chrono::steady_clock::now();
  int rebased = 0;
  for (;;) {
    uint64_t missing = 0;
    for (const auto& c : impl_->counts)
      if (!c->writer && c->counted && c->alive.load()) missing += lockstep::shortfall(totals, c->topic, c->n.load(), c->offset);
    const auto now = std::chrono::steady_clock::now();
    if (missing == 0) break;
    if (stop != nullptr && stop->load()) {
      rebased = -1;
      break;
    }
    if (missing != last_missing) {
      last_missing = missing;
      progress_at = now;
    } else if (now - progress_at > give_up) {
      for (const auto& c : impl_->counts) {
        if (c->writer || !c->counted || !c->alive.load()) continue;
        const uint64_t short_by = lockstep::shortfall(totals, c->topic, c->n.load(), c->offset);
        if (short_by == 0) continue;
        spdlog::warn("[{}] lock-step: {} sample(s) on '{}' never arrived (written before this reader matched?); "
                     "re-based", service_, short_by, c->topic);
        c->offset = lockstep::settledOffset(totals, c->topic, c->n.load());
        ++rebased;
      }
      break;
    }
    impl_->processed_cv.wait_for(lock, std::chrono::milliseconds(1));
  }
  // The offsets change only at a re-base. Re-settling them after a satisfied check (as this did until stop 21) put
  // an offset back to 0 whenever a sample for the next tick had already arrived (n ahead of the totals, which is
  // normal: peers answer the same tick concurrently), so a reader that had missed one sample at start-up was one
  // short again at the next quiet tick and waited out the give-up: the magnet bench's planner-status stall
  // (docs/bench.md). The totals never decrease (every incarnation's counts stay in them, rotamag/clock/lockstep.h).
  impl_->count_waiters.fetch_sub(1);
  return rebased;
}

// ---------------------------------------------------------------- health

void Node::setState(HealthState s) {
  {
    std::lock_guard<std::mutex> lock(impl_->health_mutex);
    if (impl_->state == s) return;
    impl_->state = s;
    impl_->publish_pending = true;
  }
  impl_->health_cv.notify_all();
}

bool Node::writtenBeforeStart(const fdds::SampleInfo& info) const {
  return info.source_timestamp.to_ns() < started_ns_;
}

bool Node::dropIfWrittenBeforeStart(const fdds::SampleInfo& info, const char* what) {
  if (!writtenBeforeStart(info)) return false;
  spdlog::info("[{}] ignored a {} written {:.3f} s before this service started (a writer's history)", service_, what,
               (started_ns_ - info.source_timestamp.to_ns()) * 1e-9);
  count("commands_from_before_start");
  return true;
}

HealthState Node::state() const {
  std::lock_guard<std::mutex> lock(impl_->health_mutex);
  return impl_->state;
}

void Node::count(const std::string& counter, uint64_t n) {
  std::lock_guard<std::mutex> lock(impl_->health_mutex);
  impl_->counters[counter] += n;
}

uint64_t Node::counter(const std::string& counter) const {
  std::lock_guard<std::mutex> lock(impl_->health_mutex);
  auto it = impl_->counters.find(counter);
  return it == impl_->counters.end() ? 0 : it->second;
}

void Node::reportError(const std::string& message) {
  spdlog::error("[{}] {}", service_, message);
  {
    std::lock_guard<std::mutex> lock(impl_->health_mutex);
    impl_->last_error = message;
    ++impl_->error_count;
    // The health thread publishes at once; a burst of errors coalesces into one sample, and the caller
    // (maybe a kHz loop) never waits on a reliable write.
    impl_->publish_pending = true;
  }
  impl_->health_cv.notify_all();
}

static_assert(static_cast<int>(HealthState::kStarting) == rotamag::msg::HEALTH_STARTING &&
                  static_cast<int>(HealthState::kOk) == rotamag::msg::HEALTH_OK &&
                  static_cast<int>(HealthState::kDegraded) == rotamag::msg::HEALTH_DEGRADED &&
                  static_cast<int>(HealthState::kError) == rotamag::msg::HEALTH_ERROR &&
                  static_cast<int>(HealthState::kStopping) == rotamag::msg::HEALTH_STOPPING,
              "HealthState (node.h) and msg::HealthState (idl/health.idl) differ");

void Node::publishHealthNow() {
  std::lock_guard<std::mutex> write_lock(impl_->health_write_mutex);
  if (!impl_->health_writer) return;
  rotamag::msg::Health& h = impl_->health_sample;
  {
    std::lock_guard<std::mutex> lock(impl_->health_mutex);
    h.header().stamp_ns(0);  // Writer::write stamps it
    h.state(static_cast<rotamag::msg::HealthState>(impl_->state));
    h.error_count(impl_->error_count);
    h.last_error(bounded(impl_->last_error, kLastErrorBound));
    auto& out = h.counters();
    out.resize(std::min(impl_->counters.size(), kMaxCounters));
    std::size_t i = 0;
    for (const auto& [name, value] : impl_->counters) {  // std::map: sorted by name
      if (i == out.size()) break;
      out[i].name(bounded(name, kCounterNameBound));
      out[i].value(value);
      ++i;
    }
  }
  impl_->health_writer->write(h);
}

}  // namespace rotamag::dds

namespace rotamag::dds::detail {

bool setOwnershipStrength(fdds::DataWriter* w, uint32_t strength) {
  fdds::DataWriterQos qos = w->get_qos();
  if (qos.ownership().kind != fdds::EXCLUSIVE_OWNERSHIP_QOS) return false;
  qos.ownership_strength().value = strength;
  return w->set_qos(qos) == ReturnCode_t::RETCODE_OK;
}

}  // namespace rotamag::dds::detail
