#pragma once
// Decodes one serialized sample (the RTPS SerializedPayload: 4-byte encapsulation header, then the data) into
// JSON, walking the type's complete TypeObject instead of a DynamicType: Fast DDS 2.9 cannot build DynamicTypes
// of remote types with sequences of structs (eProsima/Fast-DDS #3296), docs/decisions.md "Monitoring: hand-decoded
// CDR". Plain (classic, XCDR1) CDR as fastddsgen 2.3 / Fast CDR 1.0 write it: each primitive aligned to its size
// (8 at most) counted from the end of the encapsulation header, strings as a uint32 length with the NUL,
// sequences as a uint32 count, arrays bare, enums as uint32, structs as their members in order.
// JSON: structs -> objects (members in IDL order), arrays/sequences -> arrays, enums -> the literal's name,
// char -> a one-character string, octet -> a number.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "rotamag/dds/type_library.h"

namespace rotamag::dds {

// A payload that does not fit its type (too short, a bound exceeded, bytes left over), an encapsulation other
// than plain CDR, or a type kind the decoder does not handle. what() names the field (e.g. "header.frame_id").
class CdrDecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::ordered_json decodeCdr(const TypeLibrary& types, const eprosima::fastrtps::types::TypeIdentifier& root,
                                 const uint8_t* payload, size_t size);

}  // namespace rotamag::dds
