// CDR (XCDR1, final structs) -> JSON from a complete TypeObject (cdr_decode.h).
#include "rotamag/dds/cdr_decode.h"

#include <algorithm>
#include <cstring>

namespace rotamag::dds {

namespace t = eprosima::fastrtps::types;
using Json = nlohmann::ordered_json;

namespace {

constexpr size_t kHeader = 4;  // encapsulation scheme (2 bytes, big-endian) + options (2 bytes)

class Decoder {
 public:
  Decoder(const TypeLibrary& types, const uint8_t* data, size_t size, bool swap)
      : types_(types), data_(data), size_(size), swap_(swap) {}

  Json value(const t::TypeIdentifier& id, const std::string& path) {
    switch (id._d()) {
      case t::TK_BOOLEAN: {
        const uint8_t b = read<uint8_t>(path);
        if (b > 1) fail(path, "boolean byte " + std::to_string(b) + " is neither 0 nor 1");
        return b == 1;
      }
      case t::TK_BYTE: return read<uint8_t>(path);
      case t::TK_CHAR8: return std::string(1, static_cast<char>(read<uint8_t>(path)));
      case t::TK_INT16: return read<int16_t>(path);
      case t::TK_UINT16: return read<uint16_t>(path);
      case t::TK_INT32: return read<int32_t>(path);
      case t::TK_UINT32: return read<uint32_t>(path);
      case t::TK_INT64: return read<int64_t>(path);
      case t::TK_UINT64: return read<uint64_t>(path);
      case t::TK_FLOAT32: return read<float>(path);
      case t::TK_FLOAT64: return read<double>(path);
      case t::TI_STRING8_SMALL: return string(id.string_sdefn().bound(), path);
      case t::TI_STRING8_LARGE: return string(id.string_ldefn().bound(), path);
      case t::TI_PLAIN_SEQUENCE_SMALL:
        return sequence(*id.seq_sdefn().element_identifier(), id.seq_sdefn().bound(), path);
      case t::TI_PLAIN_SEQUENCE_LARGE:
        return sequence(*id.seq_ldefn().element_identifier(), id.seq_ldefn().bound(), path);
      case t::TI_PLAIN_ARRAY_SMALL: {
        const auto& b = id.array_sdefn().array_bound_seq();
        return array(*id.array_sdefn().element_identifier(), std::vector<uint32_t>(b.begin(), b.end()), 0, path);
      }
      case t::TI_PLAIN_ARRAY_LARGE: {
        const auto& b = id.array_ldefn().array_bound_seq();
        return array(*id.array_ldefn().element_identifier(), std::vector<uint32_t>(b.begin(), b.end()), 0, path);
      }
      case t::EK_COMPLETE: return hashed(id, path);
      case t::EK_MINIMAL:
        fail(path, "only a minimal TypeObject is known (no member names); a complete one is needed");
      default:
        fail(path, "type kind 0x" + hex(id._d()) + " (" + types_.describe(id) + ") is not supported");
    }
    return nullptr;
  }

  size_t position() const { return pos_; }

 private:
  static std::string hex(unsigned v) {
    char b[8];
    std::snprintf(b, sizeof b, "%02x", v);
    return b;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw CdrDecodeError("CDR field '" + (path.empty() ? std::string("(sample)") : path) + "' at byte " +
                         std::to_string(pos_) + ": " + what);
  }

  void need(size_t n, const std::string& path) const {
    if (pos_ + n > size_) {
      fail(path, "the payload ends at byte " + std::to_string(size_) + ", " + std::to_string(n) + " more needed");
    }
  }

  // Classic CDR: a primitive of n bytes starts at a multiple of min(n, 8) counted from the data's start.
  void align(size_t n) {
    n = std::min<size_t>(n, 8);
    const size_t offset = pos_ - kHeader;
    pos_ = kHeader + (offset + n - 1) / n * n;
  }

  template <class T>
  T read(const std::string& path) {
    align(sizeof(T));
    need(sizeof(T), path);
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, data_ + pos_, sizeof(T));
    if (swap_) std::reverse(bytes, bytes + sizeof(T));
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  Json string(uint32_t bound, const std::string& path) {
    const uint32_t length = read<uint32_t>(path);  // includes the terminating NUL
    if (length == 0) return "";                    // some writers send an empty string as length 0
    if (bound != 0 && length > bound + 1) {
      fail(path, "string of " + std::to_string(length - 1) + " characters exceeds its bound " + std::to_string(bound));
    }
    need(length, path);
    if (data_[pos_ + length - 1] != 0) fail(path, "string is not NUL-terminated");
    std::string s(reinterpret_cast<const char*>(data_ + pos_), length - 1);
    pos_ += length;
    return s;
  }

  Json sequence(const t::TypeIdentifier& element, uint32_t bound, const std::string& path) {
    const uint32_t count = read<uint32_t>(path);
    if (bound != 0 && count > bound) {
      fail(path, "sequence of " + std::to_string(count) + " elements exceeds its bound " + std::to_string(bound));
    }
    return elements(element, count, path);
  }

  // `count` consecutive elements. Runs of fixed-size numbers (an image's octets, a matrix's doubles) are checked
  // for room once and read in a tight loop, without an element path each.
  Json elements(const t::TypeIdentifier& element, uint32_t count, const std::string& path) {
    Json out = Json::array();
    if (count > 0 && numericRun(element._d(), count, out.get_ref<Json::array_t&>(), path)) return out;
    if (count > size_ - pos_ && element._d() != t::EK_COMPLETE) {  // every element takes at least one byte
      fail(path, std::to_string(count) + " elements claimed, more than the bytes left");
    }
    for (uint32_t i = 0; i < count; ++i) out.push_back(value(element, path + "[" + std::to_string(i) + "]"));
    return out;
  }

  template <class T, class As>
  void run(uint32_t count, Json::array_t& out, const std::string& path) {
    align(sizeof(T));
    need(static_cast<size_t>(count) * sizeof(T), path);
    out.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
      uint8_t bytes[sizeof(T)];
      std::memcpy(bytes, data_ + pos_, sizeof(T));
      if (swap_) std::reverse(bytes, bytes + sizeof(T));
      T v;
      std::memcpy(&v, bytes, sizeof(T));
      out.emplace_back(static_cast<As>(v));
      pos_ += sizeof(T);
    }
  }

  bool numericRun(t::octet kind, uint32_t count, Json::array_t& out, const std::string& path) {
    switch (kind) {
      case t::TK_BYTE: run<uint8_t, uint64_t>(count, out, path); return true;
      case t::TK_INT16: run<int16_t, int64_t>(count, out, path); return true;
      case t::TK_UINT16: run<uint16_t, uint64_t>(count, out, path); return true;
      case t::TK_INT32: run<int32_t, int64_t>(count, out, path); return true;
      case t::TK_UINT32: run<uint32_t, uint64_t>(count, out, path); return true;
      case t::TK_INT64: run<int64_t, int64_t>(count, out, path); return true;
      case t::TK_UINT64: run<uint64_t, uint64_t>(count, out, path); return true;
      case t::TK_FLOAT32: run<float, double>(count, out, path); return true;
      case t::TK_FLOAT64: run<double, double>(count, out, path); return true;
      default: return false;  // booleans (checked per byte), chars, strings, structs: element by element
    }
  }

  Json array(const t::TypeIdentifier& element, const std::vector<uint32_t>& bounds, size_t dim,
             const std::string& path) {
    if (dim + 1 == bounds.size()) return elements(element, bounds[dim], path);
    Json out = Json::array();
    for (uint32_t i = 0; i < bounds[dim]; ++i) {
      out.push_back(array(element, bounds, dim + 1, path + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  Json hashed(const t::TypeIdentifier& id, const std::string& path) {
    const t::CompleteTypeObject* o = types_.find(id);
    if (o == nullptr) fail(path, "its type " + id.equivalence_hash_to_string() + " has not been discovered");
    switch (o->_d()) {
      case t::TK_STRUCTURE: {
        const auto& s = o->struct_type();
        if (s.struct_flags().IS_MUTABLE() || s.struct_flags().IS_APPENDABLE()) {
          fail(path, s.header().detail().type_name() + " is not a final struct (mutable/appendable need XCDR2)");
        }
        Json out = Json::object();
        if (s.header().base_type()._d() != t::TK_NONE) out = value(s.header().base_type(), path);
        for (const auto& m : s.member_seq()) {
          const std::string& name = m.detail().name();
          if (m.common().member_flags().IS_OPTIONAL()) fail(path + name, "optional members are not supported");
          out[name] = value(m.common().member_type_id(), path.empty() ? name : path + "." + name);
        }
        return out;
      }
      case t::TK_ENUM: {
        const auto& e = o->enumerated_type();
        const int32_t v = read<int32_t>(path);  // Fast CDR 1.0 writes every enum as 32 bits
        for (const auto& lit : e.literal_seq()) {
          if (lit.common().value() == v) return lit.detail().name();
        }
        return v;  // a value this type does not name: shown as the number
      }
      case t::TK_ALIAS: return value(o->alias_type().body().common().related_type(), path);
      case t::TK_SEQUENCE: {
        const auto& sq = o->sequence_type();
        return sequence(sq.element().common().type(), sq.header().common().bound(), path);
      }
      case t::TK_ARRAY: {
        const auto& a = o->array_type();
        const auto& b = a.header().common().bound_seq();
        return array(a.element().common().type(), std::vector<uint32_t>(b.begin(), b.end()), 0, path);
      }
      default: fail(path, "type kind 0x" + hex(o->_d()) + " (" + types_.describe(id) + ") is not supported");
    }
  }

  const TypeLibrary& types_;
  const uint8_t* data_;
  size_t size_;
  bool swap_;
  size_t pos_ = kHeader;
};

bool hostIsLittleEndian() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

}  // namespace

Json decodeCdr(const TypeLibrary& types, const t::TypeIdentifier& root, const uint8_t* payload, size_t size) {
  if (payload == nullptr || size < kHeader) {
    throw CdrDecodeError("CDR payload of " + std::to_string(size) + " bytes has no encapsulation header");
  }
  const unsigned scheme = (static_cast<unsigned>(payload[0]) << 8) | payload[1];
  if (scheme != 0x0000 && scheme != 0x0001) {
    throw CdrDecodeError("CDR encapsulation scheme " + std::to_string(scheme) +
                         " is not plain CDR (0 = CDR_BE, 1 = CDR_LE); parameter lists and XCDR2 are not decoded");
  }
  const bool little = scheme == 0x0001;
  Decoder d(types, payload, size, little != hostIsLittleEndian());
  Json out = d.value(root, "");
  // Options' low two bits: padding bytes the writer appended to reach a multiple of 4 (XTypes 7.6.3.1.2).
  const size_t padding = payload[3] & 0x3u;
  const size_t left = size - d.position();
  if (left > std::max<size_t>(padding, 3)) {
    throw CdrDecodeError("CDR payload has " + std::to_string(left) + " bytes left after the sample: it does not match "
                         "the type " + types.describe(root));
  }
  return out;
}

}  // namespace rotamag::dds
