// What a rotamag sample costs before any transport: constructing one generated message and serializing it, as every
// write and every take does. fastddsgen 2.3's constructors re-register the IDL file's TypeObjects on each call
// (eProsima/Fast-DDS-Gen#184); idl/register_once.cmake makes that once per process. Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"

namespace {

template <class T>
void construct(benchmark::State& state) {
  for (auto _ : state) {
    T sample;
    benchmark::DoNotOptimize(&sample);
  }
}

template <class P>
void constructAndSerialize(benchmark::State& state) {
  P type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  for (auto _ : state) {
    typename P::type sample;
    payload.length = 0;
    benchmark::DoNotOptimize(type.serialize(&sample, &payload));
  }
}

void BM_ConstructCoilCommand(benchmark::State& s) { construct<rotamag::msg::CoilCommand>(s); }
void BM_ConstructRotatingFieldSetpoint(benchmark::State& s) { construct<rotamag::msg::RotatingFieldSetpoint>(s); }
void BM_ConstructAndSerializeCoilState(benchmark::State& s) {
  constructAndSerialize<rotamag::msg::CoilStatePubSubType>(s);
}

}  // namespace

BENCHMARK(BM_ConstructCoilCommand)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ConstructRotatingFieldSetpoint)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ConstructAndSerializeCoilState)->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();
