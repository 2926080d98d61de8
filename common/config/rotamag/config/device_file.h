#pragma once
// Device files (deploy/config/devices/*.yaml) -> DeviceDescription: the ONE reader of a device file, shared by the
// plant simulator (rotamag::plant::loadDeviceSpec builds its dynamics from it) and the localization
// (rotamag::camera::loadDeviceGeometry takes the helix and head from it), so both see the same numbers and the
// same errors (docs/decisions.md, "One device-file reader (issue 8)").
//
// Validated on load with YamlReader: unknown keys are errors, and every error is a ConfigError
// "file:line: key: reason". Fluid-independent: viscosity and density are the plant's (plant.yaml); field magnitude
// and step-out limits are the planner's (planner.yaml).
//
// File layout (type helical_swimmer, seed ch.2 fig.2 and sec.4.2-4.3):
//   type: helical_swimmer                  optional, the default (rolling_sphere below)
//   device_id: swimmer1                    1..31 characters (IDL string<32>)
//   helix: {turns, radius, pitch, filament_radius}
//   head: {radius, offset}                 optional (no head: radius 0)
//   magnet: {direction, moment} or {direction, remanence, radius, length}
//   mass, volume, center_of_mass_offset (optional, 0)
//   resistance_model: rft | measured       optional, rft
//   measured: {a11, a22, b11, viscosity}   optional (defaults: the seed's sec.4.3 values)
//
// type rolling_sphere (seed ch.4 fig.4(c)):
//   device_id, magnet (as above, at the centre)
//   sphere: {radius}                       volume = 4/3 pi r^3
//   mass [kg] or density [kg/m^3]          exactly one (the whole body)
//   drag: {translation_factor, rotation_factor}   optional, 1 = Stokes in an unbounded fluid
//
// type rolling_cylinder (seed ch.3 fig.4-5), on the floor:
//   device_id, magnet (as above, at the centre; direction perpendicular to the cylinder axis x_b)
//   cylinder: {diameter, length}
//   mass [kg] or density [kg/m^3]
//   drag: {rotational_drag, distance_per_revolution, translation_factor (1), rotation_factor (1)}
//                                          c [N m s] of ch.3 eq 3 while rolling; advance per turn [m]
//
// type threaded_capsule (seed ch.4 fig.4(d)), in a lumen (plant.yaml `lumen:`):
//   device_id, magnet (as above, at the centre; direction perpendicular to the capsule axis x_b)
//   capsule: {length, diameter}            end to end; over the thread crests
//   thread: {pitch, depth, handedness}     handedness right (default) | left
//   mass [kg]                              the whole capsule (the lumen is dry: no buoyancy)
//   friction: {rotational_drag, thread_anisotropy, axial_drag (optional, 0), load_fraction (optional, 0)}
//                                          c [N m s] of ch.4 eq 18; along/across-thread ratio in (0,1); [N s/m];
//                                          part of the friction proportional to the normal force, in [0,1)
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"  // ConfigError
#include "rotamag/device/device_description.h"
#include "rotamag/device/device_types.h"
#include "rotamag/util/types.h"

namespace rotamag {

// DeviceType, DeviceDescription, ResistanceModel, MeasuredResistance and validate(DeviceDescription) are plain data
// in the core (rotamag/device/device_description.h); the names a file may give `type:` come from the device-type
// registry (rotamag/device/device_types.h: deviceTypeName, acceptedDeviceTypes, makeDeviceModel).

// Reads and validates a device file; throws ConfigError "path:line: key: reason".
DeviceDescription loadDeviceFile(const std::string& path);

}  // namespace rotamag
