#pragma once
// A DataReader of RawSampleType on a discovered topic, with QoS the topic's writers accept: reliable only if
// every writer is, transient-local only if every writer is (a late `echo` then gets the latched sample too).
// Samples arrive on a Fast DDS thread through `on_sample`.
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds_introspect.h"
#include "raw_sample_type.h"

namespace rotamag::cli {

class RawTopicReader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const RawSample&, const eprosima::fastdds::dds::SampleInfo&)>;
  RawTopicReader(Introspection& dds, const std::string& topic, const Introspection::TopicType& type, Callback on_sample);
  ~RawTopicReader() override;
  RawTopicReader(const RawTopicReader&) = delete;
  RawTopicReader& operator=(const RawTopicReader&) = delete;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Callback on_sample_;
};

}  // namespace rotamag::cli
