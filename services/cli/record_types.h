#pragma once
// The DDS type of a recorded topic, kept in its MCAP channel's metadata so `rotamag export` decodes and
// `rotamag replay` republishes it without any participant on the original domain: the type name, the complete
// TypeIdentifier the writer announced, and every complete TypeObject reachable from it (as learnt on the wire,
// rotamag/dds/type_library.h), each CDR-serialized (Fast CDR, little endian) and hex-encoded; plus the writers'
// QoS the recorder matched. docs/recording.md "Channels".
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fastrtps/types/TypeIdentifier.h>
#include <fastrtps/types/TypeObject.h>

#include "rotamag/dds/type_library.h"

namespace rotamag::cli {

// Channel metadata keys.
inline constexpr const char* kTypeNameKey = "dds_type";
inline constexpr const char* kTypeIdentifierKey = "dds_type_identifier";
inline constexpr const char* kTypeObjectsKey = "dds_type_objects";
inline constexpr const char* kReliableKey = "dds_reliable";
inline constexpr const char* kTransientLocalKey = "dds_transient_local";

struct RecordedType {
  std::string type_name;
  eprosima::fastrtps::types::TypeIdentifier id;
  rotamag::dds::TypeLibrary library;  // complete for `id`
  // The same complete TypeObjects as stored, each with its identifier (what `rotamag replay` announces).
  std::vector<std::pair<eprosima::fastrtps::types::TypeIdentifier, eprosima::fastrtps::types::TypeObject>> objects;
  bool reliable = false;
  bool transient_local = false;
};

// The channel metadata for a topic of `type_name`/`id` whose TypeObjects `library` holds. Throws
// std::invalid_argument if a reachable type is missing from `library`.
std::map<std::string, std::string> recordedTypeMetadata(const std::string& type_name,
                                                        const eprosima::fastrtps::types::TypeIdentifier& id,
                                                        const rotamag::dds::TypeLibrary& library, bool reliable,
                                                        bool transient_local);

// Back from a channel's metadata; throws std::invalid_argument naming the key that is missing or malformed.
RecordedType recordedTypeFrom(const std::map<std::string, std::string>& metadata);

}  // namespace rotamag::cli
