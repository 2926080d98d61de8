#pragma once
// The invariant of a file reader: it loads cleanly, or throws one of its documented exception types with a
// message that names the file (the readers prefix "file:line: key: why"). Another exception type, a message
// without the file, a crash or an ASan/UBSan report is a finding.
#include <exception>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include <yaml-cpp/exceptions.h>

#include "fuzz_support.h"
#include "rotamag/util/config_error.h"

namespace rotamag::fuzz {

// The message starts with a path the input itself gives (an absolute reference: "/x/plant.yaml: cannot open
// file"), so it names the file that failed.
inline bool namesGivenPath(const std::string& message, const uint8_t* data, std::size_t size) {
  const std::size_t colon = message.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  const std::string text(reinterpret_cast<const char*>(data), size);
  return text.find(message.substr(0, colon)) != std::string::npos;
}

// Calls load(path) on the fuzz bytes written to a file `name` (its extension matters to no reader, but keeps
// messages readable). Documented... are the exception types the reader's header promises.
template <class... Documented, class Load>
void fuzzFileReader(const uint8_t* data, std::size_t size, const std::string& name, Load&& load) {
  const std::string path = writeInputFile(data, size, name);
  try {
    load(path);
  } catch (const std::exception& e) {
    // yaml-cpp's own errors (a subscript on a scalar, a failed conversion) derive from std::runtime_error but
    // name neither the file nor the key: one escaping a reader is a finding whatever the documented type.
    if (dynamic_cast<const YAML::Exception*>(&e) != nullptr)
      fuzzFinding(std::string("yaml-cpp exception escaped the reader: ") + e.what());
    const bool documented = (... || (dynamic_cast<const Documented*>(&e) != nullptr));
    if (!documented)
      fuzzFinding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
    if (!namesFile(e.what(), path) && !namesGivenPath(e.what(), data, size))
      fuzzFinding(std::string("error does not name the file: ") + e.what());
  }
}

// The same for a reader with a from-text entry (parseX(text, origin)): `origin` must appear in the message.
template <class... Documented, class Parse>
void fuzzTextReader(const uint8_t* data, std::size_t size, const std::string& origin, Parse&& parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text, origin);
  } catch (const std::exception& e) {
    // yaml-cpp's own errors (a subscript on a scalar, a failed conversion) derive from std::runtime_error but
    // name neither the file nor the key: one escaping a reader is a finding whatever the documented type.
    if (dynamic_cast<const YAML::Exception*>(&e) != nullptr)
      fuzzFinding(std::string("yaml-cpp exception escaped the reader: ") + e.what());
    const bool documented = (... || (dynamic_cast<const Documented*>(&e) != nullptr));
    if (!documented)
      fuzzFinding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
    if (std::string(e.what()).find(origin) == std::string::npos)
      fuzzFinding(std::string("error does not name the origin: ") + e.what());
  }
}

}  // namespace rotamag::fuzz
