// The recorder's file side (docs/performance.md "Recording"): McapWriter::write of camera-frame-sized messages
// (a 640x480 mono8 CameraFrame is 307,280 bytes on the wire) and of pose-sized ones, chunking and both CRCs
// included, into a file in the build tree's folder (page cache). The requirement is 2 cameras x 30 fps =
// 60 frames/s = 18.4 MB/s; the margin is items_per_second / 60. The DDS side (reception, copy into the
// callback) is measured end to end by the integration test RecordReplay.RoundTrip (recorder CPU per frame).
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "rotamag/record/mcap_writer.h"

namespace {

void writeMessages(benchmark::State& state, size_t size) {
  const std::string path = "bench_record_" + std::to_string(::getpid()) + ".mcap";
  std::vector<uint8_t> payload(size);
  for (size_t i = 0; i < size; ++i) payload[i] = static_cast<uint8_t>(i * 7);
  payload[0] = 0;
  payload[1] = 1;  // CDR_LE
  auto writer = std::make_unique<rotamag::record::McapWriter>(path);
  uint16_t channel = writer->addChannel(0, "rotamag/camera/frame", "cdr", {});
  uint64_t t = 1'700'000'000'000'000'000ull, n = 0, in_file = 0;
  for (auto _ : state) {
    writer->write(channel, static_cast<uint32_t>(++n), t, t, payload.data(), payload.size());
    t += 16'666'667;
    in_file += size;
    if (in_file > (256u << 20)) {  // keep the file at a few hundred MB: close (summary, footer) and start again
      writer->close();
      writer = std::make_unique<rotamag::record::McapWriter>(path);
      channel = writer->addChannel(0, "rotamag/camera/frame", "cdr", {});
      in_file = 0;
    }
  }
  writer->close();
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(size));
}

void BM_McapWriteCameraFrame640x480(benchmark::State& state) { writeMessages(state, 307'280); }
void BM_McapWritePose(benchmark::State& state) { writeMessages(state, 284); }

BENCHMARK(BM_McapWriteCameraFrame640x480)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_McapWritePose)->MinTime(1.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
