// RawTopicReader: a type-erased reader on a discovered topic (raw_topic_reader.h).
#include "raw_topic_reader.h"

#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace rotamag::cli {

namespace fdds = eprosima::fastdds::dds;

namespace {
// Large enough for rotamag's biggest sample (a 1280x960 mono8 CameraFrame, 1.2 MB) with room to spare; the
// reader allocates per sample (DYNAMIC_REUSABLE), so the bound costs nothing.
constexpr uint32_t kMaxPayload = 8u * 1024u * 1024u;
}  // namespace

RawTopicReader::RawTopicReader(Introspection& dds, const std::string& topic, const Introspection::TopicType& type,
                               Callback on_sample)
    : participant_(dds.participant()), on_sample_(std::move(on_sample)) {
  fdds::TypeSupport ts(new RawSampleType(type.type_name, kMaxPayload));
  if (ts.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register the type-erased type '" + type.type_name + "'");
  }
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  topic_ = participant_->create_topic(topic, type.type_name, fdds::TOPIC_QOS_DEFAULT);
  if (subscriber_ == nullptr || topic_ == nullptr) {
    throw std::runtime_error("cannot create a subscriber/topic for '" + topic + "'");
  }
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = type.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = type.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  // Ownership must match the writers' kind (DDS RxO); an exclusive reader hears the owning writer only.
  if (type.exclusive) qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 64;
  qos.resource_limits().max_samples = 64;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = 64;
  qos.resource_limits().allocated_samples = 4;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
  reader_ = subscriber_->create_datareader(topic_, qos, this, fdds::StatusMask::data_available());
  if (reader_ == nullptr) throw std::runtime_error("cannot create a DataReader on '" + topic + "'");
}

RawTopicReader::~RawTopicReader() {
  if (reader_ != nullptr) {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  if (subscriber_ != nullptr) participant_->delete_subscriber(subscriber_);
  if (topic_ != nullptr) participant_->delete_topic(topic_);
}

void RawTopicReader::on_data_available(fdds::DataReader* reader) {
  RawSample sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) on_sample_(sample, info);
  }
}

}  // namespace rotamag::cli
