// `rotamag echo`'s decoder (rotamag/dds/cdr_decode.h): CDR -> JSON from the complete TypeObject, and the JSON
// text, for the largest rotamag samples: a CoilCommand with a full 256-sample schedule and a 640x480 CameraFrame.
// Whether echo keeps up with a topic is decode + dump per sample against the topic's period.
#include <benchmark/benchmark.h>

#include <fastrtps/types/TypeObjectFactory.h>

#include "rotamag/dds/cdr_decode.h"
#include "rotamag/msg/all_type_objects.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/coilPubSubTypes.h"

namespace {

namespace t = eprosima::fastrtps::types;

// The type and its dependencies from this process's generated registrations (echo gets them from the wire).
const t::TypeIdentifier& library(rotamag::dds::TypeLibrary& lib, const std::string& name) {
  rotamag::msg::registerAllTypeObjects();
  auto* f = t::TypeObjectFactory::get_instance();
  const t::TypeIdentifier* id = f->get_type_identifier(name, true);
  lib.add(*id, *f->get_type_object(name, true));
  for (int round = 0; round < 5; ++round) {
    for (const auto& m : lib.missing(*id)) lib.add(m, *f->get_type_object(&m));
  }
  return *id;
}

template <class P>
std::vector<uint8_t> serialize(typename P::type& s) {
  P type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&s)());
  type.serialize(&s, &payload);
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <class P>
void decode(benchmark::State& state, typename P::type& sample, const std::string& name, bool dump) {
  rotamag::dds::TypeLibrary lib;
  const auto& id = library(lib, name);
  const auto bytes = serialize<P>(sample);
  size_t chars = 0;
  for (auto _ : state) {
    auto j = rotamag::dds::decodeCdr(lib, id, bytes.data(), bytes.size());
    if (dump) chars += j.dump().size();
    benchmark::DoNotOptimize(j);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
  state.counters["payload_bytes"] = static_cast<double>(bytes.size());
  if (dump) state.counters["json_chars"] = static_cast<double>(chars) / static_cast<double>(state.iterations());
}

rotamag::msg::CoilCommand coilCommand() {
  rotamag::msg::CoilCommand c;
  c.header().frame_id("world");
  for (int i = 0; i < 256; ++i) {
    rotamag::msg::CoilSample s;
    s.current() = {0.1 * i, -0.2 * i, 0.3 / (i + 1)};
    s.current_rate() = {1.0 / (i + 1), 2.0, -3.5};
    c.schedule().push_back(s);
  }
  return c;
}

rotamag::msg::CameraFrame cameraFrame() {
  rotamag::msg::CameraFrame f;
  f.width(640);
  f.height(480);
  f.encoding("mono8");
  f.data().resize(640 * 480);
  for (size_t i = 0; i < f.data().size(); ++i) f.data()[i] = static_cast<uint8_t>(i * 31);
  return f;
}

void BM_DecodeCoilCommand256(benchmark::State& s) {
  auto c = coilCommand();
  decode<rotamag::msg::CoilCommandPubSubType>(s, c, "rotamag::msg::CoilCommand", false);
}
void BM_DecodeAndDumpCoilCommand256(benchmark::State& s) {
  auto c = coilCommand();
  decode<rotamag::msg::CoilCommandPubSubType>(s, c, "rotamag::msg::CoilCommand", true);
}
void BM_DecodeCameraFrame640x480(benchmark::State& s) {
  auto f = cameraFrame();
  decode<rotamag::msg::CameraFramePubSubType>(s, f, "rotamag::msg::CameraFrame", false);
}
void BM_DecodeAndDumpCameraFrame640x480(benchmark::State& s) {
  auto f = cameraFrame();
  decode<rotamag::msg::CameraFramePubSubType>(s, f, "rotamag::msg::CameraFrame", true);
}
BENCHMARK(BM_DecodeCoilCommand256)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeAndDumpCoilCommand256)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeCameraFrame640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeAndDumpCameraFrame640x480)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
