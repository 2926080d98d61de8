// The CDR decoder (rotamag/dds/cdr_decode.h) against samples serialized by the generated types: every topic type
// decodes to the fields it was filled with (rotamag_samples.h builds the expected JSON independently), in IDL
// order; a big-endian payload (Fast CDR written by hand) decodes the same; malformed payloads and unknown
// types fail with the field named.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/dds/cdr_decode.h"
#include "rotamag/msg/all_type_objects.h"
#include "rotamag_samples.h"
#include "yaml_from_json.h"

namespace {

namespace t = eprosima::fastrtps::types;
namespace s = rotamag::testing::samples;
using rotamag::dds::CdrDecodeError;
using rotamag::dds::decodeCdr;
using rotamag::dds::TypeLibrary;

void registerTypes() { rotamag::msg::registerAllTypeObjects(); }

// The complete TypeObject of `name` and of everything it needs, from this process's generated registrations
// (the wire path, discovery + TypeLookup, is the integration test's).
const t::TypeIdentifier& fillLibrary(TypeLibrary& lib, const std::string& name, bool nested = true) {
  registerTypes();
  auto* factory = t::TypeObjectFactory::get_instance();
  const t::TypeIdentifier* id = factory->get_type_identifier(name, true);
  const t::TypeObject* obj = factory->get_type_object(name, true);
  if (id == nullptr || obj == nullptr) throw std::runtime_error("no complete TypeObject registered for " + name);
  lib.add(*id, *obj);
  for (int round = 0; nested && round < 10; ++round) {
    for (const auto& m : lib.missing(*id)) {
      const t::TypeObject* o = factory->get_type_object(&m);
      if (o == nullptr) throw std::runtime_error("no TypeObject for a dependency of " + name);
      lib.add(m, *o);
    }
  }
  return *id;
}

template <class P>
std::vector<uint8_t> serialize(typename P::type& sample) {
  P type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("generated serialize failed");
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

nlohmann::json decodeToJson(const TypeLibrary& lib, const t::TypeIdentifier& id, const std::vector<uint8_t>& bytes) {
  return nlohmann::json::parse(decodeCdr(lib, id, bytes.data(), bytes.size()).dump());
}

struct DecodeEveryType {
  int checked = 0;
  template <class P>
  void operator()(const char* name) {
    SCOPED_TRACE(name);
    typename P::type sample;
    s::Gen g;
    g.k = checked * 100;  // different values per type
    const nlohmann::json expected = s::fill(sample, g);
    TypeLibrary lib;
    const auto& id = fillLibrary(lib, std::string("rotamag::msg::") + name);
    EXPECT_TRUE(lib.missing(id).empty());
    const nlohmann::json got = decodeToJson(lib, id, serialize<P>(sample));
    EXPECT_EQ(got, expected) << "differences (JSON patch from expected): " << nlohmann::json::diff(expected, got).dump();
    ++checked;
  }
};

TEST(CdrDecode, EveryTopicTypeDecodesToTheFieldsItWasFilledWith) {
  DecodeEveryType v;
  s::forEachTopicType(v);
  EXPECT_EQ(v.checked, 22);
}

TEST(CdrDecode, MembersComeInIdlOrder) {
  rotamag::msg::CoilCommand c;
  s::Gen g;
  s::fill(c, g);
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::CoilCommand");
  const auto bytes = serialize<rotamag::msg::CoilCommandPubSubType>(c);
  const auto j = decodeCdr(lib, id, bytes.data(), bytes.size());
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"header", "current", "current_rate", "enabled", "source_frame_stamp_ns",
                                            "schedule_period", "safe_ramp_time", "schedule"}));
}

TEST(CdrDecode, BigEndianPayloadDecodesTheSame) {
  rotamag::msg::Health h;
  s::Gen g;
  const nlohmann::json expected = s::fill(h, g);
  std::vector<char> buffer(rotamag::msg::Health::getCdrSerializedSize(h) + 8);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  h.serialize(ser);
  std::vector<uint8_t> bytes(buffer.begin(), buffer.begin() + static_cast<long>(ser.getSerializedDataLength()));
  ASSERT_EQ(bytes[1], 0);  // CDR_BE
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::Health");
  EXPECT_EQ(decodeToJson(lib, id, bytes), expected);
}

TEST(CdrDecode, TruncatedPayloadNamesTheField) {
  rotamag::msg::Health h;
  s::Gen g;
  s::fill(h, g);
  auto bytes = serialize<rotamag::msg::HealthPubSubType>(h);
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::Health");
  bytes.resize(bytes.size() - 20);  // inside last_error (256-char bound, half full)
  try {
    decodeCdr(lib, id, bytes.data(), bytes.size());
    FAIL() << "a truncated payload decoded";
  } catch (const CdrDecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("'last_error'"), std::string::npos) << e.what();
  }
}

TEST(CdrDecode, BytesLeftOverAreAnError) {
  rotamag::msg::VelocityCommand v;
  s::Gen g;
  s::fill(v, g);
  auto bytes = serialize<rotamag::msg::VelocityCommandPubSubType>(v);
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::VelocityCommand");
  EXPECT_NO_THROW(decodeCdr(lib, id, bytes.data(), bytes.size()));
  bytes.insert(bytes.end(), 8, 0);
  EXPECT_THROW(decodeCdr(lib, id, bytes.data(), bytes.size()), CdrDecodeError);
}

TEST(CdrDecode, SequenceOverItsBoundIsAnError) {
  rotamag::msg::Health h;
  s::Gen g;
  s::fill(h, g);
  auto bytes = serialize<rotamag::msg::HealthPubSubType>(h);
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::Health");
  // counters' length (uint32 LE) follows header, service, pid and state; find it by its value 3.
  const auto j = decodeCdr(lib, id, bytes.data(), bytes.size());
  ASSERT_EQ(j["counters"].size(), 3u);
  size_t at = 0;
  for (size_t i = 4; i + 4 <= bytes.size(); i += 4) {
    if (bytes[i] == 3 && bytes[i + 1] == 0 && bytes[i + 2] == 0 && bytes[i + 3] == 0) { at = i; break; }
  }
  ASSERT_NE(at, 0u);
  bytes[at] = 33;  // bound is 32
  try {
    decodeCdr(lib, id, bytes.data(), bytes.size());
    FAIL() << "a sequence over its bound decoded";
  } catch (const CdrDecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("'counters'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bound 32"), std::string::npos) << e.what();
  }
}

TEST(CdrDecode, UndiscoveredNestedTypeIsReportedNotGuessed) {
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::Health", /*nested=*/false);
  // Missing: SampleHeader, HealthState, Counter (Health's own TypeObject is known).
  EXPECT_EQ(lib.missing(id).size(), 3u);
  rotamag::msg::Health h;
  s::Gen g;
  s::fill(h, g);
  const auto bytes = serialize<rotamag::msg::HealthPubSubType>(h);
  try {
    decodeCdr(lib, id, bytes.data(), bytes.size());
    FAIL() << "decoded without the nested types";
  } catch (const CdrDecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("has not been discovered"), std::string::npos) << e.what();
  }
}

TEST(CdrDecode, NonCdrEncapsulationIsRefused) {
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::Vector3");
  std::vector<uint8_t> pl_cdr = {0x00, 0x03, 0, 0, 1, 0, 0, 0};
  EXPECT_THROW(decodeCdr(lib, id, pl_cdr.data(), pl_cdr.size()), CdrDecodeError);
}

TEST(CdrDecode, YamlRoundTripKeepsEveryValue) {
  rotamag::msg::DevicePose p;
  s::Gen g;
  const nlohmann::json expected = s::fill(p, g);
  TypeLibrary lib;
  const auto& id = fillLibrary(lib, "rotamag::msg::DevicePose");
  const auto bytes = serialize<rotamag::msg::DevicePosePubSubType>(p);
  const YAML::Node y = YAML::Load(rotamag::cli::yamlFromJson(decodeCdr(lib, id, bytes.data(), bytes.size())));
  EXPECT_EQ(y["header"]["frame_id"].as<std::string>(), expected["header"]["frame_id"].get<std::string>());
  EXPECT_EQ(y["header"]["seq"].as<uint64_t>(), expected["header"]["seq"].get<uint64_t>());
  EXPECT_EQ(y["frame_stamp_ns"].as<int64_t>(), expected["frame_stamp_ns"].get<int64_t>());
  EXPECT_EQ(y["track_id"].as<uint32_t>(), expected["track_id"].get<uint32_t>());
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(y["position_covariance"][i].as<double>(), expected["position_covariance"][i].get<double>());
  }
  EXPECT_EQ(y["position"]["z"].as<double>(), expected["position"]["z"].get<double>());
  EXPECT_EQ(y["axis_valid"].as<bool>(), true);
}

}  // namespace
