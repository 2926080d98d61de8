#include "rotamag/drive/comedi_coil_port.h"

#include <comedilib.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotamag::drive {

void ComediCoilPort::fail(const std::string& what) const {
  throw std::runtime_error("comedi " + cfg_.device + ": " + what + ": " + comedi_strerror(comedi_errno()));
}

ComediCoilPort::ComediCoilPort(const ComediPortConfig& cfg, const std::array<ChannelLimits, 3>& limits) : cfg_(cfg) {
  // Out-of-range physical values become the nearest code, not NaN-handling special values.
  comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);
  dev_ = comedi_open(cfg_.device.c_str());
  if (dev_ == nullptr) fail("cannot open device (is the comedi driver loaded and the device configured?)");
  try {
    if (cfg_.subdevice < 0) {
      subdevice_ = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AO, 0);
      if (subdevice_ < 0) fail("no analog-output subdevice");
    } else {
      subdevice_ = cfg_.subdevice;
      const int type = comedi_get_subdevice_type(dev_, subdevice_);
      if (type < 0) fail("subdevice " + std::to_string(subdevice_) + " does not exist");
      if (type != COMEDI_SUBD_AO)
        throw std::runtime_error("comedi " + cfg_.device + ": subdevice " + std::to_string(subdevice_) +
                                 " is not an analog output");
    }
    const int n_channels = comedi_get_n_channels(dev_, subdevice_);
    for (int c = 0; c < 3; ++c) {
      const int ch = cfg_.channels[c];
      if (ch >= n_channels)
        throw std::runtime_error("comedi " + cfg_.device + ": channel " + std::to_string(ch) + " out of range (" +
                                 std::to_string(n_channels) + " channels)");
      int r = cfg_.range;
      if (r < 0) {
        r = comedi_find_range(dev_, subdevice_, ch, UNIT_volt, cfg_.voltage_range[0], cfg_.voltage_range[1]);
        if (r < 0) fail("no range covering the configured voltage_range on channel " + std::to_string(ch));
      } else if (r >= comedi_get_n_ranges(dev_, subdevice_, ch)) {
        throw std::runtime_error("comedi " + cfg_.device + ": range index " + std::to_string(r) +
                                 " out of range on channel " + std::to_string(ch));
      }
      const comedi_range* info = comedi_get_range(dev_, subdevice_, ch, r);
      if (info == nullptr) fail("cannot read range " + std::to_string(r));
      if (info->unit != UNIT_volt)
        throw std::runtime_error("comedi " + cfg_.device + ": range " + std::to_string(r) + " is not in volts");
      range_index_[c] = static_cast<unsigned int>(r);
      range_[c] = {info->min, info->max, info->unit};
      maxdata_[c] = comedi_get_maxdata(dev_, subdevice_, ch);
      // Every current the allocator may command must be expressible: otherwise the DAQ would clip silently.
      const double lo = std::min(volts(c, -limits[c].max_current), volts(c, limits[c].max_current));
      const double hi = std::max(volts(c, -limits[c].max_current), volts(c, limits[c].max_current));
      if (lo < info->min || hi > info->max) {
        std::ostringstream os;
        os << "comedi " << cfg_.device << ": channel " << ch << ": +-" << limits[c].max_current << " A maps to ["
           << lo << ", " << hi << "] V, outside the DAQ range [" << info->min << ", " << info->max
           << "] V (check volts_per_amp / offset_volts / range)";
        throw std::runtime_error(os.str());
      }
    }
    if (cfg_.measure.enabled) openInputs(limits);
    zero();
  } catch (...) {
    comedi_close(dev_);
    dev_ = nullptr;
    throw;
  }
}

void ComediCoilPort::openInputs(const std::array<ChannelLimits, 3>& limits) {
  const ComediMeasureConfig& m = cfg_.measure;
  const std::string where = "comedi " + cfg_.device + ": measure: ";
  if (m.subdevice < 0) {
    ai_subdevice_ = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AI, 0);
    if (ai_subdevice_ < 0) fail("measure: no analog-input subdevice");
  } else {
    ai_subdevice_ = m.subdevice;
    const int type = comedi_get_subdevice_type(dev_, ai_subdevice_);
    if (type < 0) fail("measure: subdevice " + std::to_string(ai_subdevice_) + " does not exist");
    if (type != COMEDI_SUBD_AI)
      throw std::runtime_error(where + "subdevice " + std::to_string(ai_subdevice_) + " is not an analog input");
  }
  ai_aref_ = m.aref == "diff" ? AREF_DIFF : m.aref == "common" ? AREF_COMMON : AREF_GROUND;
  const int n_channels = comedi_get_n_channels(dev_, ai_subdevice_);
  for (int c = 0; c < 3; ++c) {
    const int ch = m.channels[c];
    if (ch >= n_channels)
      throw std::runtime_error(where + "channel " + std::to_string(ch) + " out of range (" +
                               std::to_string(n_channels) + " channels)");
    int r = m.range;
    if (r < 0) {
      r = comedi_find_range(dev_, ai_subdevice_, ch, UNIT_volt, m.voltage_range[0], m.voltage_range[1]);
      if (r < 0) fail("measure: no range covering the configured voltage_range on channel " + std::to_string(ch));
    } else if (r >= comedi_get_n_ranges(dev_, ai_subdevice_, ch)) {
      throw std::runtime_error(where + "range index " + std::to_string(r) + " out of range on channel " +
                               std::to_string(ch));
    }
    const comedi_range* info = comedi_get_range(dev_, ai_subdevice_, ch, r);
    if (info == nullptr) fail("measure: cannot read range " + std::to_string(r));
    if (info->unit != UNIT_volt)
      throw std::runtime_error(where + "range " + std::to_string(r) + " is not in volts");
    ai_range_index_[c] = static_cast<unsigned int>(r);
    ai_scale_[c] = {info->min, info->max, comedi_get_maxdata(dev_, ai_subdevice_, ch), m.amps_per_volt[c],
                    m.offset_volts[c]};
    // A monitor that saturates inside the rating would read "at the limit" exactly when it matters.
    const std::array<double, 2> span = measurableAmps(ai_scale_[c]);
    if (span[0] > -limits[c].max_current || span[1] < limits[c].max_current) {
      std::ostringstream os;
      os << where << "channel " << ch << ": the input measures [" << span[0] << ", " << span[1]
         << "] A, less than +-" << limits[c].max_current << " A (check amps_per_volt / offset_volts / range)";
      throw std::runtime_error(os.str());
    }
  }
}

bool ComediCoilPort::readCurrents(Vec3& currents, uint32_t& out_of_range) {
  if (ai_subdevice_ < 0) return false;
  out_of_range = 0;
  for (int c = 0; c < 3; ++c) {
    lsampl_t raw = 0;
    const unsigned int ch = static_cast<unsigned int>(cfg_.measure.channels[c]);
    const int rc = cfg_.measure.settle_ns > 0
                       ? comedi_data_read_delayed(dev_, ai_subdevice_, ch, ai_range_index_[c], ai_aref_, &raw,
                                                  static_cast<unsigned int>(cfg_.measure.settle_ns))
                       : comedi_data_read(dev_, ai_subdevice_, ch, ai_range_index_[c], ai_aref_, &raw);
    if (rc < 0) fail("read of input channel " + std::to_string(ch) + " failed");
    const CurrentReading r = rawToAmps(raw, ai_scale_[c]);
    currents[c] = r.amps;
    if (r.out_of_range) out_of_range |= 1u << c;
  }
  return true;
}

ComediCoilPort::~ComediCoilPort() {
  if (dev_ == nullptr) return;
  try {
    zero();
  } catch (...) {
    // Nothing more can be done in a destructor; the device is closed regardless.
  }
  comedi_close(dev_);
}

void ComediCoilPort::writeVolts(int c, double v) {
  comedi_range r{range_[c].min, range_[c].max, range_[c].unit};
  v = std::clamp(v, r.min, r.max);
  const lsampl_t code = comedi_from_phys(v, &r, maxdata_[c]);
  if (comedi_data_write(dev_, subdevice_, cfg_.channels[c], range_index_[c], AREF_GROUND, code) < 0)
    fail("write to channel " + std::to_string(cfg_.channels[c]) + " failed");
}

void ComediCoilPort::writeCurrents(const Vec3& currents, const Vec3& /*rates: the amplifiers close their own loop*/,
                           bool enabled) {
  for (int c = 0; c < 3; ++c) {
    const double i = enabled && std::isfinite(currents[c]) ? currents[c] : 0.0;
    writeVolts(c, volts(c, i));
  }
}

void ComediCoilPort::zero() {
  for (int c = 0; c < 3; ++c) writeVolts(c, volts(c, 0.0));
}

}  // namespace rotamag::drive
