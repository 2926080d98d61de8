// Recorded DDS types in MCAP channel metadata (record_types.h).
#include "record_types.h"

#include <stdexcept>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/types/TypeObject.h>

namespace rotamag::cli {

namespace t = eprosima::fastrtps::types;
namespace fcdr = eprosima::fastcdr;

namespace {
std::string hex(const char* data, size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  s.reserve(2 * n);
  for (size_t i = 0; i < n; ++i) {
    const auto b = static_cast<unsigned char>(data[i]);
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

std::vector<char> unhex(const std::string& s, const char* key) {
  if (s.size() % 2 != 0) throw std::invalid_argument(std::string("channel metadata '") + key + "': odd hex length");
  auto nibble = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw std::invalid_argument(std::string("channel metadata '") + key + "': not hex");
  };
  std::vector<char> out(s.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<char>(nibble(s[2 * i]) * 16 + nibble(s[2 * i + 1]));
  return out;
}

// Fast CDR skips its alignment padding without writing it, and a FastBuffer that grows is realloc'd memory: the
// padding bytes would be whatever the heap held, and the same type's metadata would differ from one recording to
// the next. So: once to learn the length, then again into zeroed memory of that length.
template <class F>
std::string serialized(F&& write) {
  fcdr::FastBuffer sizing;  // grows as needed
  fcdr::Cdr measure(sizing, fcdr::Cdr::LITTLE_ENDIANNESS, fcdr::Cdr::DDS_CDR);
  write(measure);
  std::vector<char> zeroed(measure.getSerializedDataLength(), 0);
  fcdr::FastBuffer buffer(zeroed.data(), zeroed.size());
  fcdr::Cdr cdr(buffer, fcdr::Cdr::LITTLE_ENDIANNESS, fcdr::Cdr::DDS_CDR);
  write(cdr);
  return hex(zeroed.data(), cdr.getSerializedDataLength());
}

const std::string& required(const std::map<std::string, std::string>& m, const char* key) {
  auto it = m.find(key);
  if (it == m.end()) {
    throw std::invalid_argument(std::string("channel metadata has no '") + key +
                                "' (not recorded by `rotamag record`?)");
  }
  return it->second;
}
}  // namespace

std::map<std::string, std::string> recordedTypeMetadata(const std::string& type_name, const t::TypeIdentifier& id,
                                                        const rotamag::dds::TypeLibrary& library, bool reliable,
                                                        bool transient_local) {
  // Every complete TypeObject reachable from `id`, found level by level: `missing` of a library that lacks them
  // names the next ones to copy over.
  rotamag::dds::TypeLibrary copied;
  std::vector<std::pair<t::TypeIdentifier, t::TypeObject>> objects;
  for (auto miss = copied.missing(id); !miss.empty(); miss = copied.missing(id)) {
    for (const auto& m : miss) {
      const t::CompleteTypeObject* c = library.find(m);
      if (c == nullptr) throw std::invalid_argument("type '" + type_name + "': " + library.describe(m) + " not learnt");
      t::TypeObject o;
      o.complete(*c);
      copied.add(m, o);
      objects.emplace_back(m, o);
    }
  }
  std::map<std::string, std::string> md;
  md[kTypeNameKey] = type_name;
  md[kTypeIdentifierKey] = serialized([&](fcdr::Cdr& cdr) { id.serialize(cdr); });
  md[kTypeObjectsKey] = serialized([&](fcdr::Cdr& cdr) {
    cdr << static_cast<uint32_t>(objects.size());
    for (auto& [i, o] : objects) {
      i.serialize(cdr);
      o.serialize(cdr);
    }
  });
  md[kReliableKey] = reliable ? "true" : "false";
  md[kTransientLocalKey] = transient_local ? "true" : "false";
  return md;
}

RecordedType recordedTypeFrom(const std::map<std::string, std::string>& metadata) {
  RecordedType r;
  r.type_name = required(metadata, kTypeNameKey);
  try {
    std::vector<char> id_bytes = unhex(required(metadata, kTypeIdentifierKey), kTypeIdentifierKey);
    fcdr::FastBuffer id_buffer(id_bytes.data(), id_bytes.size());
    fcdr::Cdr id_cdr(id_buffer, fcdr::Cdr::LITTLE_ENDIANNESS, fcdr::Cdr::DDS_CDR);
    r.id.deserialize(id_cdr);

    std::vector<char> obj_bytes = unhex(required(metadata, kTypeObjectsKey), kTypeObjectsKey);
    fcdr::FastBuffer obj_buffer(obj_bytes.data(), obj_bytes.size());
    fcdr::Cdr cdr(obj_buffer, fcdr::Cdr::LITTLE_ENDIANNESS, fcdr::Cdr::DDS_CDR);
    uint32_t n = 0;
    cdr >> n;
    for (uint32_t k = 0; k < n; ++k) {
      t::TypeIdentifier i;
      t::TypeObject o;
      i.deserialize(cdr);
      o.deserialize(cdr);
      if (!r.library.add(i, o)) throw std::invalid_argument("a type object that is not complete");
      r.objects.emplace_back(i, o);
    }
  } catch (const fcdr::exception::Exception& e) {
    throw std::invalid_argument(std::string("channel metadata '") + kTypeObjectsKey + "' of '" + r.type_name +
                                "' does not deserialize: " + e.what());
  }
  if (!r.library.missing(r.id).empty()) {
    throw std::invalid_argument("channel metadata of '" + r.type_name + "': type objects incomplete (" +
                                r.library.describe(r.library.missing(r.id).front()) + " missing)");
  }
  auto flag = [&](const char* key) {
    auto it = metadata.find(key);
    return it != metadata.end() && it->second == "true";
  };
  r.reliable = flag(kReliableKey);
  r.transient_local = flag(kTransientLocalKey);
  return r;
}

}  // namespace rotamag::cli
