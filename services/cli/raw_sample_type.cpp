// RawSampleType: serialized bytes in, serialized bytes out (raw_sample_type.h).
#include "raw_sample_type.h"

#include <cstring>

namespace rotamag::cli {

RawSampleType::RawSampleType(const std::string& type_name, uint32_t max_serialized_size) {
  setName(type_name.c_str());
  m_typeSize = max_serialized_size;
  m_isGetKeyDefined = false;  // rotamag's IDL types have no @key
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawSampleType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* s = static_cast<RawSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<uint32_t>(s->bytes.size());
  payload->encapsulation = s->bytes[1] == 1 ? CDR_LE : CDR_BE;
  return true;
}

bool RawSampleType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawSampleType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawSampleType::createData() { return new RawSample(); }

void RawSampleType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawSampleType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace rotamag::cli
