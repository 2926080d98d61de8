#pragma once
// The omgidl schema of a recorded topic type (MCAP registry, schema encoding "omgidl": the schema name is the
// type's fully qualified IDL name, "rotamag::msg::CameraFrame"; the data is IDL text with every definition the
// type needs and no #include). Built from the project's idl/*.idl, embedded at build time
// (common/record/embed_idl.cmake): the file that defines the type, preceded by the files it includes (in
// include order, each once), their #include lines removed. docs/recording.md "Schemas".
#include <optional>
#include <string>
#include <vector>

namespace rotamag::record {

struct IdlFile {
  std::string name;  // "camera.idl"
  std::string text;
};

// idl/*.idl as they were at build time, by file name.
const std::vector<IdlFile>& embeddedIdlFiles();

// The omgidl schema text of `type_name` ("rotamag::msg::CameraFrame") from `files`, or std::nullopt if no file
// defines a struct or enum of that name in those modules. Throws std::invalid_argument for an #include of a
// file that is not among `files`.
std::optional<std::string> omgidlSchema(const std::string& type_name, const std::vector<IdlFile>& files = embeddedIdlFiles());

}  // namespace rotamag::record
