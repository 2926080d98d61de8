// The device-type registry (name -> type -> model factory).
#include "rotamag/device/device_types.h"

#include "rotamag/device/helical_swimmer.h"
#include "rotamag/device/rolling_cylinder.h"
#include "rotamag/device/rolling_sphere.h"
#include "rotamag/device/threaded_capsule.h"
#include "rotamag/util/config_error.h"

namespace rotamag::device {
namespace {

std::unique_ptr<DeviceModel> makeHelicalSwimmer(const DeviceDescription& d, const DeviceEnvironment& env) {
  return std::make_unique<HelicalSwimmerModel>(HelicalSwimmerModel::make(d, env.fluid, env.gravity));
}

std::unique_ptr<DeviceModel> makeRollingSphere(const DeviceDescription& d, const DeviceEnvironment& env) {
  return std::make_unique<RollingSphereModel>(RollingSphereModel::make(d, env.fluid, env.gravity));
}

std::unique_ptr<DeviceModel> makeRollingCylinder(const DeviceDescription& d, const DeviceEnvironment& env) {
  return std::make_unique<RollingCylinderModel>(RollingCylinderModel::make(d, env.fluid, env.gravity));
}

std::unique_ptr<DeviceModel> makeThreadedCapsule(const DeviceDescription& d, const DeviceEnvironment& env) {
  return std::make_unique<ThreadedCapsuleModel>(ThreadedCapsuleModel::make(d, env.gravity));
}

// Every device type a file may name.
const DeviceTypeEntry kRegistry[] = {
    {"helical_swimmer", DeviceType::kHelicalSwimmer, &makeHelicalSwimmer},
    {"rolling_sphere", DeviceType::kRollingSphere, &makeRollingSphere},
    {"threaded_capsule", DeviceType::kThreadedCapsule, &makeThreadedCapsule},
    {"rolling_cylinder", DeviceType::kRollingCylinder, &makeRollingCylinder},
};

}  // namespace

const DeviceTypeEntry* findDeviceType(const std::string& name) {
  for (const DeviceTypeEntry& e : kRegistry)
    if (name == e.name) return &e;
  return nullptr;
}

const DeviceTypeEntry* findDeviceType(DeviceType type) {
  for (const DeviceTypeEntry& e : kRegistry)
    if (type == e.type) return &e;
  return nullptr;
}

std::string acceptedDeviceTypeList() {
  std::string list;
  for (const DeviceTypeEntry& e : kRegistry) list += std::string(list.empty() ? "" : ", ") + e.name;
  return list;
}

std::unique_ptr<DeviceModel> makeDeviceModel(const DeviceDescription& description, const DeviceEnvironment& env) {
  const DeviceTypeEntry* e = findDeviceType(description.type);
  if (!e)
    throw ConfigError((description.source_file.empty() ? std::string("device") : description.source_file) +
                      ": type: unsupported device type (accepted: " + acceptedDeviceTypeList() + ")");
  return e->make(description, env);
}

}  // namespace rotamag::device

namespace rotamag {

const char* deviceTypeName(DeviceType type) {
  const device::DeviceTypeEntry* e = device::findDeviceType(type);
  return e ? e->name : "unknown";
}

std::vector<std::string> acceptedDeviceTypes() {
  std::vector<std::string> out;
  for (const device::DeviceTypeEntry& e : device::kRegistry) out.emplace_back(e.name);
  return out;
}

}  // namespace rotamag
