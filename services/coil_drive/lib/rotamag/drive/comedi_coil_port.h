#pragma once
// CoilPort on a comedilib analog-output subdevice: one DAQ channel per amplifier, as the seed drove its three
// AMC S16A8 servo amplifiers from a Sensoray 626 (seed ch.2 sec.4.1). Compiled when libcomedi is found
// (ROTAMAG_HAVE_COMEDI). The amplifier command voltage per channel is offset_volts + volts_per_amp * current.
// The S16A8 has no enable line wired here: "disabled" commands 0 A (the offset voltage).
// With comedi.measure.enabled it also reads the amplifiers' current monitors on an analog-input subdevice
// (comedi_data_read), converted by rawToAmps (analog_input.h): the drive then publishes measured currents.
#include <array>
#include <string>
#include "rotamag/control/field_allocation.h"
#include "rotamag/drive/analog_input.h"
#include "rotamag/drive/coil_port.h"
#include "rotamag/drive/drive_config.h"

typedef struct comedi_t_struct comedi_t;

namespace rotamag::drive {

class ComediCoilPort : public CoilPort {
 public:
  // Opens the device, finds the subdevice and range, checks that +-max_current of every channel maps inside
  // the DAQ's output range (and, when measuring, inside the input range), and writes 0 A. Throws
  // std::runtime_error with the reason on any failure.
  ComediCoilPort(const ComediPortConfig& cfg, const std::array<ChannelLimits, 3>& limits);
  ~ComediCoilPort() override;  // writes 0 A on every channel, then closes the device
  ComediCoilPort(const ComediCoilPort&) = delete;
  ComediCoilPort& operator=(const ComediCoilPort&) = delete;

  void writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) override;
  void zero() override;
  std::string name() const override { return "comedi:" + cfg_.device; }
  bool canMeasure() const override { return cfg_.measure.enabled; }
  bool readCurrents(Vec3& currents, uint32_t& out_of_range) override;

  int subdevice() const { return subdevice_; }
  int inputSubdevice() const { return ai_subdevice_; }  // -1 when not measuring
  // Output voltage [V] commanded for `current` [A] on channel c (before the DAQ's quantisation).
  double volts(int c, double current) const { return cfg_.offset_volts[c] + cfg_.volts_per_amp[c] * current; }

 private:
  struct Range {
    double min = 0;
    double max = 0;
    unsigned int unit = 0;
  };

  void writeVolts(int c, double v);
  void openInputs(const std::array<ChannelLimits, 3>& limits);
  [[noreturn]] void fail(const std::string& what) const;

  ComediPortConfig cfg_;
  comedi_t* dev_ = nullptr;
  int subdevice_ = -1;
  std::array<unsigned int, 3> range_index_{};
  std::array<Range, 3> range_{};
  std::array<unsigned int, 3> maxdata_{};
  // Analog input (measure)
  int ai_subdevice_ = -1;
  unsigned int ai_aref_ = 0;
  std::array<unsigned int, 3> ai_range_index_{};
  std::array<AnalogInputScale, 3> ai_scale_{};
};

}  // namespace rotamag::drive
