#pragma once
// Shared by every fuzz target (tests/fuzz/*_fuzz.cpp): the invariants a target asserts and the helpers that turn
// fuzz bytes into inputs. A target returns normally for a clean result or the documented error; anything else is
// a finding: fuzzFinding() prints why and aborts, so libFuzzer (and the corpus replay) record the input.
//   readers:    a clean load, or the documented exception whose message names the file (file:line: key: why);
//   validators: accepted, or rejected with a non-empty reason; an accepted sample applied to the real
//               consumer (allocator, planner) gives finite outputs within their limits.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "rotamag/util/types.h"

namespace rotamag::fuzz {

// Removes the scratch folder of writeInputFile (if made): abort() skips the atexit clean-up.
void removeScratchFolder();

[[noreturn]] inline void fuzzFinding(const std::string& why) {
  removeScratchFolder();
  std::fprintf(stderr, "FUZZ FINDING: %s\n", why.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void fuzzCheck(bool ok, const std::string& why) {
  if (!ok) fuzzFinding(why);
}

// Consumes fuzz bytes as the fields of a sample. Past the end every read gives zero, so any input decodes.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

  uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  bool boolean() { return byte() & 1; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | byte();
    return v;
  }
  // A double that is often one of the values validators must handle (NaN, +-inf, +-0, huge, tiny, the
  // limits' neighbourhood), else scaled `around` or raw bits.
  double number(double around = 1.0) {
    const uint8_t kind = byte();
    switch (kind % 16) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -std::numeric_limits<double>::infinity();
      case 3: return 0.0;
      case 4: return -0.0;
      case 5: return std::numeric_limits<double>::max();
      case 6: return -std::numeric_limits<double>::max();
      case 7: return std::numeric_limits<double>::denorm_min();
      case 8: {  // raw bits
        uint64_t bits = (uint64_t(u32()) << 32) | u32();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return v;
      }
      default: {  // a value of the expected size: around * [-2, 2)
        const double unit = static_cast<int32_t>(u32()) / 1073741824.0;
        return around * unit;
      }
    }
  }
  Vec3 vec3(double around = 1.0) {
    const double x = number(around), y = number(around), z = number(around);
    return Vec3(x, y, z);
  }
  // A unit vector most of the time (so later checks are reached), else anything.
  Vec3 axis() {
    Vec3 v = vec3();
    if (byte() % 4 != 0 && v.allFinite() && v.norm() > 1e-6 && std::isfinite(v.norm())) v.normalize();
    return v;
  }
  std::string text(std::size_t max_len) {
    const std::size_t n = byte() % (max_len + 1);
    std::string s;
    for (std::size_t i = 0; i < n && p_ < end_; ++i) s.push_back(static_cast<char>(byte()));
    return s;
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

// The fuzz input as a file `name` in a scratch folder whose other entries are links to deploy/config's, so
// the relative references a config makes (devices/, calibration/, cameras/) resolve as in the shipped tree.
// Returns the file's path; the folder lives for the process.
std::string writeInputFile(const uint8_t* data, std::size_t size, const std::string& name);

// True when `message` names the file (its path or its base name) or a file it references (in its folder).
bool namesFile(const std::string& message, const std::string& path);

}  // namespace rotamag::fuzz
