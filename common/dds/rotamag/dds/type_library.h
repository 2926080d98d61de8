#pragma once
// The TypeObjects a monitoring tool has learnt about on the wire (a writer's discovery data carries its topic
// type's complete TypeObject; the types nested in it come from the TypeLookup service), keyed by their
// TypeIdentifier. No DDS entity here: it only stores and resolves, so the CDR decoder (cdr_decode.h) and its
// unit tests need no participant. docs/dds.md "Type lookup".
#include <map>
#include <string>
#include <vector>

#include <fastrtps/types/TypeIdentifier.h>
#include <fastrtps/types/TypeObject.h>

namespace rotamag::dds {

class TypeLibrary {
 public:
  // Stores a complete TypeObject under its (hashed) identifier. Minimal TypeObjects carry no member names and
  // are refused (returns false); so are identifiers that are not hashes.
  bool add(const eprosima::fastrtps::types::TypeIdentifier& id, const eprosima::fastrtps::types::TypeObject& object);

  // The complete TypeObject of a hashed identifier, or nullptr if it has not been learnt (yet).
  const eprosima::fastrtps::types::CompleteTypeObject* find(const eprosima::fastrtps::types::TypeIdentifier& id) const;

  // The hashed identifiers reachable from `root` (itself included) whose TypeObject is still missing: what to
  // ask the TypeLookup service for. Empty once `root` can be decoded.
  std::vector<eprosima::fastrtps::types::TypeIdentifier> missing(const eprosima::fastrtps::types::TypeIdentifier& root) const;

  // A readable name of the type an identifier stands for ("double", "string<32>", "rotamag::msg::Vector3[3]").
  std::string describe(const eprosima::fastrtps::types::TypeIdentifier& id) const;

  size_t size() const { return types_.size(); }

  // The key types_ uses: equivalence kind + the 14-byte hash; "" for identifiers that are not hashes.
  static std::string hashKey(const eprosima::fastrtps::types::TypeIdentifier& id);

 private:
  void collectMissing(const eprosima::fastrtps::types::TypeIdentifier& id, std::map<std::string, bool>& seen,
                      std::vector<eprosima::fastrtps::types::TypeIdentifier>& out) const;
  std::map<std::string, eprosima::fastrtps::types::CompleteTypeObject> types_;
};

}  // namespace rotamag::dds
