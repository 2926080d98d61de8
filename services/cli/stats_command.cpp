// rotamag stats: keyed type-erased readers of the Fast DDS statistics topics -> stats_samples.h (stats_command.h).
#include "stats_command.h"

#include <chrono>
#include <cstring>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds_introspect.h"
#include "raw_sample_type.h"
#include "rotamag/dds/node.h"
#include "stats_samples.h"

namespace rotamag::cli {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// The statistics types are keyed (GUIDs): a reader of them must be WITH_KEY to match. The bytes are kept as sent;
// the instance handle is the key's bytes folded into 16 (Fast DDS sends the key hash inline, so this is rarely used).
class KeyedRawType : public fdds::TopicDataType {
 public:
  KeyedRawType(const std::string& name, uint32_t key_size) : key_size_(key_size) {
    setName(name.c_str());
    m_typeSize = 4096;
    m_isGetKeyDefined = true;
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }
  bool serialize(void*, rtps::SerializedPayload_t*) override { return false; }  // read-only
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<RawSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, rtps::InstanceHandle_t* handle, bool) override {
    const auto& b = static_cast<RawSample*>(data)->bytes;
    if (b.size() < 4 + key_size_) return false;
    std::memset(handle->value, 0, 16);
    for (uint32_t i = 0; i < key_size_; ++i) handle->value[i % 16] ^= static_cast<uint8_t>(b[4 + i] + 31 * (i / 16));
    return true;
  }

 private:
  uint32_t key_size_;
};

class StatsReader : public fdds::DataReaderListener {
 public:
  StatsReader(fdds::DomainParticipant* p, fdds::Subscriber* sub, const StatsTopic& t, StatsAggregator& agg,
              std::mutex& m)
      : participant_(p), subscriber_(sub), kind_(t.kind), agg_(agg), mutex_(m) {
    fdds::TypeSupport ts(new KeyedRawType(t.type, t.key_size));
    ts.register_type(participant_);  // a second topic of the same type finds it registered
    topic_ = participant_->create_topic(t.name, t.type, fdds::TOPIC_QOS_DEFAULT);
    if (topic_ == nullptr) throw std::runtime_error(std::string("cannot create topic ") + t.name);
    // As Fast DDS recommends for statistics readers (reliable, transient-local), with room for many entities.
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 100;
    qos.resource_limits().max_samples = 100000;
    qos.resource_limits().max_instances = 1000;
    qos.resource_limits().max_samples_per_instance = 100;
    qos.resource_limits().allocated_samples = 64;
    qos.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
    qos.data_sharing().off();
    reader_ = subscriber_->create_datareader(topic_, qos, this, fdds::StatusMask::data_available());
    if (reader_ == nullptr) throw std::runtime_error(std::string("cannot create a DataReader on ") + t.name);
  }
  ~StatsReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    participant_->delete_topic(topic_);
  }
  void on_data_available(fdds::DataReader* reader) override {
    RawSample sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto s = decodeStatsSample(kind_, sample.bytes);
      if (!s) continue;
      std::lock_guard<std::mutex> l(mutex_);
      agg_.add(kind_, *s, info.source_timestamp.to_ns() * 1e-9);
      ++received;
    }
  }
  size_t received = 0;

 private:
  fdds::DomainParticipant* participant_;
  fdds::Subscriber* subscriber_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  StatsKind kind_;
  StatsAggregator& agg_;
  std::mutex& mutex_;
};

}  // namespace

int runStats(const StatsOptions& o) {
  rotamag::dds::shutdown::install();
  Introspection dds;
  StatsAggregator agg;
  std::mutex m;
  size_t received = 0;
  {
    fdds::Subscriber* sub = dds.participant()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (sub == nullptr) throw std::runtime_error("cannot create a subscriber for the statistics topics");
    std::vector<std::unique_ptr<StatsReader>> readers;
    for (const auto& t : statsTopics()) readers.push_back(std::make_unique<StatsReader>(dds.participant(), sub, t, agg, m));
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(o.window_s * 1000));
    while (std::chrono::steady_clock::now() < end && !rotamag::dds::shutdown::requested())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (auto& r : readers) {
      std::lock_guard<std::mutex> l(m);
      received += r->received;
    }
    readers.clear();
    dds.participant()->delete_subscriber(sub);
  }
  std::map<std::string, std::string> topic_of;
  for (const auto& e : dds.endpoints()) topic_of[e.guid] = e.topic;
  auto topics = agg.perTopic(topic_of);
  if (!o.topic.empty()) {
    std::vector<TopicStats> only;
    for (const auto& t : topics)
      if (t.topic == o.topic) only.push_back(t);
    topics = only;
  }
  if (o.json) std::cout << statsJson(topics, o.window_s).dump(2) << std::endl;
  else std::cout << statsTable(topics, o.window_s);
  if (received == 0 || topics.empty()) {
    std::cerr << "rotamag stats: no statistics " << (o.topic.empty() ? "" : "of '" + o.topic + "' ") << "within "
              << o.window_s << " s on domain " << dds.domain()
              << " (start the services with ROTAMAG_DDS_STATISTICS=1, docs/dds.md \"Statistics\")" << std::endl;
    return 3;
  }
  return 0;
}

StatsCommand::StatsCommand(CLI::App& app) {
  stats_ = app.add_subcommand("stats", "Fast DDS statistics per topic: throughput, samples/s, latency, repairs");
  stats_->add_option("--window", options_.window_s, "seconds of statistics to collect")->check(CLI::Range(1.0, 3600.0));
  stats_->add_option("--topic", options_.topic, "only this topic");
  stats_->add_flag("--json", options_.json, "JSON instead of a table");
}

std::optional<int> StatsCommand::run() const {
  if (!*stats_) return std::nullopt;
  return runStats(options_);
}

}  // namespace rotamag::cli
