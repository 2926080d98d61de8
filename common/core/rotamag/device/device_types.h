#pragma once
// The device-type registry: a device file's `type:` name -> its DeviceType and the factory of its model. The one
// list of names every process accepts (the device-file reader checks `type:` against it). Adding a type (rolling
// sphere/cylinder, threaded capsule, soft-magnetic body, seed ch.3-5) = one entry here + its DeviceModel + its keys
// in the device-file reader.
#include <memory>
#include <string>
#include <vector>

#include "rotamag/device/device_description.h"
#include "rotamag/device/device_model.h"

namespace rotamag {

// The name used in device files ("helical_swimmer"); "unknown" for a type not in the registry.
const char* deviceTypeName(DeviceType type);
// Every accepted `type:` value, in file spelling.
std::vector<std::string> acceptedDeviceTypes();

}  // namespace rotamag

namespace rotamag::device {

using DeviceModelFactory = std::unique_ptr<DeviceModel> (*)(const DeviceDescription&, const DeviceEnvironment&);

struct DeviceTypeEntry {
  const char* name;            // file spelling
  DeviceType type;
  DeviceModelFactory make;
};

// nullptr when the name is not registered.
const DeviceTypeEntry* findDeviceType(const std::string& name);
const DeviceTypeEntry* findDeviceType(DeviceType type);
// "helical_swimmer, ..." for error messages.
std::string acceptedDeviceTypeList();

// Builds the model of the description's type; ConfigError naming the file and listing the known types when the
// type is not registered, or the model's own ConfigError.
std::unique_ptr<DeviceModel> makeDeviceModel(const DeviceDescription& description, const DeviceEnvironment& env);

}  // namespace rotamag::device
