// Replayed topics announce the recorded types (replay_types.h).
#include "replay_types.h"

#include <cstdio>
#include <stdexcept>

#include <fastrtps/types/TypeObjectFactory.h>

namespace rotamag::cli {

namespace t = eprosima::fastrtps::types;

std::string declaredTypeName(const t::TypeObject& object) {
  if (object._d() != t::EK_COMPLETE) return "";
  const t::CompleteTypeObject& c = object.complete();
  switch (c._d()) {
    case t::TK_STRUCTURE: return c.struct_type().header().detail().type_name();
    case t::TK_ENUM: return c.enumerated_type().header().detail().type_name();
    case t::TK_ALIAS: return c.alias_type().header().detail().type_name();
    case t::TK_UNION: return c.union_type().header().detail().type_name();
    case t::TK_BITMASK: return c.bitmask_type().header().detail().type_name();
    case t::TK_BITSET: return c.bitset_type().header().detail().type_name();
    default: return "";
  }
}

namespace {
std::string hashText(const t::TypeIdentifier& id) {
  std::string s;
  char b[3];
  for (size_t i = 0; i < 14; ++i) {
    std::snprintf(b, sizeof b, "%02x", id.equivalence_hash()[i]);
    s += b;
  }
  return s;
}

// The factory keys its identifiers by name and keeps the first one given for a name; a recorded object whose name
// already stands for another identifier (the compiled, newer version of that type) is kept under a name of its own,
// so that TypeLookup (which looks up by identifier) still answers for the recorded one.
void registerRecordedObject(const t::TypeIdentifier& id, const t::TypeObject& object) {
  auto* factory = t::TypeObjectFactory::get_instance();
  if (factory->get_type_object(&id) != nullptr) return;  // already known, e.g. a type shared by two channels
  std::string name = declaredTypeName(object);
  const t::TypeIdentifier* taken = name.empty() ? nullptr : factory->get_type_identifier(name, true);
  if (name.empty() || (taken != nullptr && !(*taken == id))) name += "#" + hashText(id);
  factory->add_type_object(name, &id, &object);
  // Fast DDS 2.9 builds a DynamicType from the TypeObject of every endpoint, local ones included
  // (PDP::check_and_notify_type_discovery). For a sequence or array of a struct it looks the element's name up among
  // the *minimal* identifiers, which a recording does not keep, and dereferences null (eProsima/Fast-DDS #3296: the
  // replay crashed creating a PositionGoal writer). An octet stand-in under the name lets that unused DynamicType be
  // built, as the monitor's "UNDEF" does (dds_introspect.h); announcing and TypeLookup use complete identifiers only.
  if (factory->get_type_identifier(name, false) == nullptr) {
    t::TypeIdentifier octet;
    octet._d(t::TK_BYTE);
    factory->add_type_identifier(name, &octet);
  }
}
}  // namespace

AnnouncedType announceRecordedType(const RecordedType& type, RawSampleType& support) {
  auto* factory = t::TypeObjectFactory::get_instance();
  const t::TypeIdentifier* compiled = factory->get_type_identifier(type.type_name, true);
  if (compiled != nullptr && *compiled == type.id) {
    // Equal complete hashes: the recorded TypeObjects are the compiled ones, nested types included (the root's
    // hash covers their hashes). Fast DDS then fills identifier, object and TypeInformation (which needs the
    // minimal TypeObjects a recording does not keep) from the factory, as for every rotamag service's writer.
    support.auto_fill_type_object(true);
    support.auto_fill_type_information(true);
    return AnnouncedType::kCompiled;
  }
  const t::TypeObject* root = nullptr;
  for (const auto& [id, object] : type.objects) {
    registerRecordedObject(id, object);
    if (id == type.id) root = &object;
  }
  if (root == nullptr) throw std::invalid_argument("type '" + type.type_name + "': its TypeObject is not recorded");
  // Set on the type support, not looked up by name: the factory may hold another version under this name.
  support.type_identifier(type.id);
  support.type_object(*root);
  support.auto_fill_type_object(false);
  support.auto_fill_type_information(false);  // a TypeInformation would name minimal objects the file lacks
  return AnnouncedType::kRecorded;
}

}  // namespace rotamag::cli
