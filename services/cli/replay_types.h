#pragma once
// What a replayed topic's writer announces about its type, so that a DDS tool on the replay domain (`rotamag echo`,
// `topics`, a second `rotamag record`) sees the same type as on the recorded domain: the type name, the complete
// TypeIdentifier and TypeObject in the writer's discovery data, and a TypeLookup answer for every nested type.
// Fast DDS 2.9 fills a writer's PID_TYPE_IDV1 / PID_TYPE_OBJECTV1 from its TopicDataType's type_identifier() /
// type_object() when set, else (auto_fill_type_object) from the TypeObjectFactory entry of the type's name, and
// PID_TYPE_INFORMATION (auto_fill_type_information) from the factory only; its TypeLookup server answers getTypes
// from the factory by identifier. docs/recording.md "Replay rules", docs/decisions.md "Replay announces the
// recorded types".
#include <string>

#include "raw_sample_type.h"
#include "record_types.h"

namespace rotamag::cli {

enum class AnnouncedType {
  kCompiled,  // the recorded type is rotamag's compiled one (same complete hash): announced as a live service does
  kRecorded,  // another type, or an older version of a rotamag type: the recording's own TypeObjects
};

// Registers in Fast DDS's TypeObjectFactory what `type`'s writer must announce and TypeLookup must answer, and sets
// `support` to announce it. Call rotamag::msg::registerAllTypeObjects() first (the compiled types are compared by
// their complete identifier). Throws std::invalid_argument if `type`'s root object is missing (recordedTypeFrom
// already refuses such a file).
AnnouncedType announceRecordedType(const RecordedType& type, RawSampleType& support);

// The name a complete TypeObject declares (struct, enum, alias, union, bitmask, bitset); "" for anonymous kinds.
std::string declaredTypeName(const eprosima::fastrtps::types::TypeObject& object);

}  // namespace rotamag::cli
