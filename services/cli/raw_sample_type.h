#pragma once
// A type-erased TopicDataType: a reader of it matches any writer whose type has the given name and keeps each
// sample's serialized bytes (encapsulation header included) for the CDR decoder (rotamag/dds/cdr_decode.h).
// It sends neither TypeObject nor TypeInformation, so matching is by type name alone (docs/dds.md "Type lookup"),
// unless its user sets them: `rotamag replay` announces the recorded type (replay_types.h).
#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace rotamag::cli {

struct RawSample {
  std::vector<uint8_t> bytes;  // the whole SerializedPayload: 4-byte encapsulation header, then the CDR data
};

class RawSampleType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // max_serialized_size: the largest payload accepted (the reader's pools size by it).
  RawSampleType(const std::string& type_name, uint32_t max_serialized_size);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace rotamag::cli
