#pragma once
// The drive's second seam: the hardware port, written and (when it can) read. The drive logic never asks
// which port it has (ARCHITECTURE: the swap between real and simulated hardware).
//   coil drive:  CoilPort (RecordingCoilPort, ComediCoilPort, SimCoilPort), services/coil_drive
//   motor drive: a motor port (motor controller / robot, or magnet commands to the plant), later work
#include <stdexcept>
#include <string>

#include "rotamag/drive_core/outputs.h"

namespace rotamag::drive {

class Port {
 public:
  virtual ~Port() = default;

  // One frame per loop tick (the allocator's outputs, within their hard limits); enabled = output stage on.
  // Must not block for long. Throws std::runtime_error on a device error (the drive faults and calls zero()).
  virtual void write(const OutputFrame& out, bool enabled) = 0;
  // The port's safe state, output disabled: exactly 0 A on a coil amplifier, zero speed on a motor. The drive
  // calls it every tick while deactivated (it does not merely stop writing), on a fault, and at shutdown.
  virtual void zero() = 0;
  virtual std::string name() const = 0;

  // Whether this port measures the actuator's state (a DAQ's analog inputs, an encoder). A port that feeds a
  // simulator does not: the simulator publishes its own state.
  virtual bool canMeasure() const { return false; }
  // Called once per tick after the write when canMeasure(). Fills `m` (value per output, NaN rate where not
  // measured) and returns true when there is a new measurement; false = nothing new this tick. Throws
  // std::runtime_error on a device error (reported; the output is not faulted by a failed read).
  virtual bool read(Measurement& /*m*/) { return false; }

  // Streamed output (docs/drive.md "Streamed output"): a port that plays an OutputSchedule ahead of time returns
  // true; the core then calls writeSchedule() in place of write() every tick (the newest schedule replaces the
  // rest of the previous one), and the port plays it on its own, past its end going to its safe output.
  virtual bool acceptsSchedule() const { return false; }
  virtual void writeSchedule(const OutputSchedule& /*s*/, bool /*enabled*/) {
    throw std::logic_error("port " + name() + " does not take output schedules");
  }
};

}  // namespace rotamag::drive
