// TypeLibrary: complete TypeObjects by TypeIdentifier hash (type_library.h).
#include "rotamag/dds/type_library.h"

#include <stdexcept>

namespace rotamag::dds {

namespace t = eprosima::fastrtps::types;

namespace {
const char* primitiveName(t::octet kind) {
  switch (kind) {
    case t::TK_BOOLEAN: return "boolean";
    case t::TK_BYTE: return "octet";
    case t::TK_INT16: return "short";
    case t::TK_INT32: return "long";
    case t::TK_INT64: return "long long";
    case t::TK_UINT16: return "unsigned short";
    case t::TK_UINT32: return "unsigned long";
    case t::TK_UINT64: return "unsigned long long";
    case t::TK_FLOAT32: return "float";
    case t::TK_FLOAT64: return "double";
    case t::TK_FLOAT128: return "long double";
    case t::TK_CHAR8: return "char";
    case t::TK_CHAR16: return "wchar";
    default: return nullptr;
  }
}

// The element of a plain collection identifier (sequence or array), or nullptr.
const t::TypeIdentifier* plainElement(const t::TypeIdentifier& id) {
  switch (id._d()) {
    case t::TI_PLAIN_SEQUENCE_SMALL: return id.seq_sdefn().element_identifier();
    case t::TI_PLAIN_SEQUENCE_LARGE: return id.seq_ldefn().element_identifier();
    case t::TI_PLAIN_ARRAY_SMALL: return id.array_sdefn().element_identifier();
    case t::TI_PLAIN_ARRAY_LARGE: return id.array_ldefn().element_identifier();
    default: return nullptr;
  }
}
}  // namespace

std::string TypeLibrary::hashKey(const t::TypeIdentifier& id) {
  if (id._d() != t::EK_COMPLETE && id._d() != t::EK_MINIMAL) return "";
  std::string key(1, static_cast<char>(id._d()));
  key.append(reinterpret_cast<const char*>(id.equivalence_hash()), 14);
  return key;
}

bool TypeLibrary::add(const t::TypeIdentifier& id, const t::TypeObject& object) {
  if (id._d() != t::EK_COMPLETE || object._d() != t::EK_COMPLETE) return false;
  types_[hashKey(id)] = object.complete();
  return true;
}

const t::CompleteTypeObject* TypeLibrary::find(const t::TypeIdentifier& id) const {
  auto it = types_.find(hashKey(id));
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<t::TypeIdentifier> TypeLibrary::missing(const t::TypeIdentifier& root) const {
  std::map<std::string, bool> seen;
  std::vector<t::TypeIdentifier> out;
  collectMissing(root, seen, out);
  return out;
}

void TypeLibrary::collectMissing(const t::TypeIdentifier& id, std::map<std::string, bool>& seen,
                                 std::vector<t::TypeIdentifier>& out) const {
  if (const t::TypeIdentifier* element = plainElement(id)) {
    collectMissing(*element, seen, out);
    return;
  }
  const std::string key = hashKey(id);
  if (key.empty() || seen.count(key) != 0) return;  // primitives and strings need nothing
  seen[key] = true;
  const t::CompleteTypeObject* object = find(id);
  if (object == nullptr) {
    out.push_back(id);
    return;
  }
  switch (object->_d()) {
    case t::TK_STRUCTURE: {
      const auto& s = object->struct_type();
      if (s.header().base_type()._d() != t::TK_NONE) collectMissing(s.header().base_type(), seen, out);
      for (const auto& m : s.member_seq()) collectMissing(m.common().member_type_id(), seen, out);
      break;
    }
    case t::TK_ALIAS: collectMissing(object->alias_type().body().common().related_type(), seen, out); break;
    case t::TK_SEQUENCE: collectMissing(object->sequence_type().element().common().type(), seen, out); break;
    case t::TK_ARRAY: collectMissing(object->array_type().element().common().type(), seen, out); break;
    default: break;  // enums, bitmasks: no dependencies
  }
}

std::string TypeLibrary::describe(const t::TypeIdentifier& id) const {
  if (const char* p = primitiveName(id._d())) return p;
  switch (id._d()) {
    case t::TI_STRING8_SMALL: return "string<" + std::to_string(id.string_sdefn().bound()) + ">";
    case t::TI_STRING8_LARGE: return "string<" + std::to_string(id.string_ldefn().bound()) + ">";
    case t::TI_STRING16_SMALL: case t::TI_STRING16_LARGE: return "wstring";
    case t::TI_PLAIN_SEQUENCE_SMALL:
      return "sequence<" + describe(*id.seq_sdefn().element_identifier()) + ", " +
             std::to_string(id.seq_sdefn().bound()) + ">";
    case t::TI_PLAIN_SEQUENCE_LARGE:
      return "sequence<" + describe(*id.seq_ldefn().element_identifier()) + ", " +
             std::to_string(id.seq_ldefn().bound()) + ">";
    case t::TI_PLAIN_ARRAY_SMALL: {
      std::string s = describe(*id.array_sdefn().element_identifier());
      for (auto b : id.array_sdefn().array_bound_seq()) s += "[" + std::to_string(b) + "]";
      return s;
    }
    case t::TI_PLAIN_ARRAY_LARGE: {
      std::string s = describe(*id.array_ldefn().element_identifier());
      for (auto b : id.array_ldefn().array_bound_seq()) s += "[" + std::to_string(b) + "]";
      return s;
    }
    default: break;
  }
  if (const t::CompleteTypeObject* o = find(id)) {
    switch (o->_d()) {
      case t::TK_STRUCTURE: return o->struct_type().header().detail().type_name();
      case t::TK_ENUM: return o->enumerated_type().header().detail().type_name();
      case t::TK_ALIAS: return o->alias_type().header().detail().type_name();
      default: return "type kind " + std::to_string(o->_d());
    }
  }
  return hashKey(id).empty() ? "type identifier kind " + std::to_string(id._d()) : "(unresolved type " + id.equivalence_hash_to_string() + ")";
}

}  // namespace rotamag::dds
