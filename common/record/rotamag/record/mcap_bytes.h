#pragma once
// MCAP serialization of the primitive field types (MCAP specification, "Serialization"): little-endian
// integers, String = uint32 length + UTF-8, Bytes = uint32 length + bytes, Map<K,V> = uint32 byte length + pairs.
// Put* append to a byte buffer; ByteCursor reads them back with bounds checks (McapFormatError names the field).
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rotamag::record {

// A file that is not valid MCAP, or one that uses what this reader does not (e.g. compressed chunks).
class McapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Bytes = std::vector<uint8_t>;

template <class T>
void putInt(Bytes& b, T v) {
  static_assert(std::is_integral_v<T>);
  for (size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * i)));
}

inline void putString(Bytes& b, const std::string& s) {
  putInt<uint32_t>(b, static_cast<uint32_t>(s.size()));
  b.insert(b.end(), s.begin(), s.end());
}

inline void putStringMap(Bytes& b, const std::map<std::string, std::string>& m) {
  Bytes body;
  for (const auto& [k, v] : m) {
    putString(body, k);
    putString(body, v);
  }
  putInt<uint32_t>(b, static_cast<uint32_t>(body.size()));
  b.insert(b.end(), body.begin(), body.end());
}

class ByteCursor {
 public:
  ByteCursor(const uint8_t* data, size_t size, std::string what) : p_(data), end_(data + size), what_(std::move(what)) {}

  template <class T>
  T getInt(const char* field) {
    need(sizeof(T), field);
    uint64_t v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<uint64_t>(p_[i]) << (8 * i);
    p_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string getString(const char* field) {
    const uint32_t n = getInt<uint32_t>(field);
    need(n, field);
    std::string s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  std::map<std::string, std::string> getStringMap(const char* field) {
    const uint32_t n = getInt<uint32_t>(field);
    need(n, field);
    ByteCursor inner(p_, n, what_ + "." + field);
    p_ += n;
    std::map<std::string, std::string> m;
    while (inner.left() > 0) {
      std::string k = inner.getString("key");
      m[k] = inner.getString("value");
    }
    return m;
  }
  // `n` bytes as a view (advances).
  const uint8_t* take(size_t n, const char* field) {
    need(n, field);
    const uint8_t* at = p_;
    p_ += n;
    return at;
  }
  size_t left() const { return static_cast<size_t>(end_ - p_); }

 private:
  void need(size_t n, const char* field) const {
    if (left() < n) {
      throw McapFormatError(what_ + ": field '" + field + "' needs " + std::to_string(n) + " bytes, " +
                            std::to_string(left()) + " left");
    }
  }
  const uint8_t* p_;
  const uint8_t* end_;
  std::string what_;
};

}  // namespace rotamag::record
