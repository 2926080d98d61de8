#pragma once
// The one error type for bad configuration (files, or descriptions built in code): the message names the file,
// the key and the reason. In the core so that models validated on construction (device types) can throw it.
#include <stdexcept>

namespace rotamag {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rotamag
