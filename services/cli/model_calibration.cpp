#include "model_calibration.h"

#include <stdexcept>

#include "rotamag/config/device_file.h"
#include "rotamag/config/environment_file.h"
#include "rotamag/device/device_types.h"
#include "rotamag/device/helical_swimmer.h"

namespace rotamag {

DeviceCalibration calibrationFromPlantModel(const std::string& plant_yaml, const std::string& device_id,
                                            double field_magnitude) {
  if (!(field_magnitude > 0)) throw std::invalid_argument("field magnitude must be > 0");
  // The plant.yaml's fluid, gravity and device files through the common readers (no plant library).
  const PlantEnvironment plant = loadPlantEnvironment(plant_yaml);
  std::unique_ptr<device::DeviceModel> model;
  for (const std::string& file : plant.device_files) {
    const DeviceDescription d = loadDeviceFile(file);
    if (device_id.empty() || d.device_id == device_id) {
      model = device::makeDeviceModel(d, plant.environment);
      break;
    }
  }
  if (!model) throw std::invalid_argument(plant_yaml + ": no device '" + device_id + "'");
  const auto* swimmer = dynamic_cast<const device::HelicalSwimmerModel*>(model.get());
  if (!swimmer)
    throw std::invalid_argument(plant_yaml + ": device '" + model->deviceId() + "' is a " +
                                deviceTypeName(model->type()) + ": model calibration supports helical_swimmer only");

  DeviceCalibration c;
  c.device_id = swimmer->deviceId();
  c.mobility = swimmer->helicalMobility();       // seed ch.2 eq 40-41
  c.weight = swimmer->net_weight.norm();         // |f| = |(m - rho V) g|
  c.gravity_direction = plant.environment.gravity.normalized();
  c.step_out_frequency = swimmer->stepOutRate(field_magnitude);
  c.field_magnitude = field_magnitude;
  c.source = "model (plant " + plant_yaml + ")";
  return c;
}

}  // namespace rotamag
