#include "dds_experiment.h"

#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/util/velocity_fit.h"

namespace rotamag {
namespace msg = rotamag::msg;

struct DdsSwimmerExperiment::Impl {
  dds::Node& node;
  DdsExperimentSettings s;
  std::unique_ptr<dds::Writer<msg::RotatingFieldSetpoint>> setpoints;
  std::unique_ptr<dds::Reader<msg::DeviceState>> truth;
  std::unique_ptr<dds::Reader<msg::DevicePose>> poses;
  std::mutex mutex;
  bool recording = false;
  std::vector<std::pair<double, Vec3>> samples;  // (t [s], position [m])
  std::vector<AxisSample> axes;                   // x_h while recording
  // On a simulated bench the experiment takes part in the lock-step: its 50 Hz setpoints come at model instants.
  std::unique_ptr<dds::ServiceClock> clock;

  Impl(dds::Node& n, DdsExperimentSettings st) : node(n), s(std::move(st)) {
    clock = std::make_unique<dds::ServiceClock>(node);
    clock->join();
    setpoints = node.makeWriter<msg::RotatingFieldSetpointPubSubType>(dds::topic::kFieldSetpoint, "setpoint");
    if (s.use_poses) {
      poses = node.makeReader<msg::DevicePosePubSubType>(
          dds::topic::kDevicePose, "stream", [this](const msg::DevicePose& m, const auto&) {
            if (m.device_id().to_string() != s.device_id) return;
            record(m.frame_stamp_ns(), Vec3(m.position().x(), m.position().y(), m.position().z()));
            if (m.axis_valid()) recordAxis(m.frame_stamp_ns(), Vec3(m.axis().x(), m.axis().y(), m.axis().z()));
          });
    } else {
      truth = node.makeReader<msg::DeviceStatePubSubType>(
          dds::topic::kGroundTruth, "stream", [this](const msg::DeviceState& m, const auto&) {
            if (m.device_id().to_string() != s.device_id) return;
            record(m.header().stamp_ns(), Vec3(m.position().x(), m.position().y(), m.position().z()));
            const auto& q = m.orientation();  // world_R_helix: x_h is the body x axis
            recordAxis(m.header().stamp_ns(), Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()) * Vec3::UnitX());
          });
    }
  }

  void record(int64_t stamp_ns, const Vec3& p) {
    std::lock_guard<std::mutex> lock(mutex);
    if (recording) samples.emplace_back(stamp_ns * 1e-9, p);
  }

  void recordAxis(int64_t stamp_ns, const Vec3& axis) {
    std::lock_guard<std::mutex> lock(mutex);
    if (recording && axis.allFinite() && axis.norm() > 0.5) axes.push_back({stamp_ns * 1e-9, axis.normalized()});
  }

  // Publishes the setpoint at 50 Hz for `seconds` (the drive's watchdog wants a steady stream).
  void hold(const Vec3& axis, double omega, double seconds) {
    Clock& clk = clock->get();
    const int64_t end = clk.nowNs() + secondsToNs(seconds);
    msg::RotatingFieldSetpoint sp;
    sp.device_id(s.device_id);
    msg::Vector3 a;
    a.x(axis.x());
    a.y(axis.y());
    a.z(axis.z());
    sp.axis(a);
    sp.angular_velocity(omega);
    sp.magnitude(s.field_magnitude);
    sp.enable(true);
    int64_t next = clk.nowNs();
    while (clk.nowNs() < end) {
      if (dds::shutdown::requested()) throw std::runtime_error("interrupted");
      sp.header().stamp_ns(0);
      setpoints->write(sp);
      next += 20'000'000;
      while (!clk.sleepUntil(next))
        if (dds::shutdown::requested()) throw std::runtime_error("interrupted");
    }
  }

  // Least-squares slope of position against time.
  Vec3 slope() {
    std::lock_guard<std::mutex> lock(mutex);
    const auto v = samples.size() < 10 ? std::nullopt
                                       : leastSquaresVelocity(samples.begin(), samples.end(),
                                                              [](const auto& s) { return s.first; },
                                                              [](const auto& s) { return s.second; });
    if (!v) throw std::runtime_error("too few position samples for device '" + s.device_id + "'");
    return *v;
  }
};

DdsSwimmerExperiment::DdsSwimmerExperiment(dds::Node& node, DdsExperimentSettings settings)
    : impl_(std::make_unique<Impl>(node, std::move(settings))) {}

DdsSwimmerExperiment::~DdsSwimmerExperiment() = default;

Vec3 DdsSwimmerExperiment::measureVelocity(const Vec3& axis, double omega) {
  Impl& m = *impl_;
  // Align: rotate about the wanted axis so the swimmer's axis converges on it (seed ch.2 sec.5 (ii)).
  m.hold(axis, m.s.align_omega, m.s.align_time);
  m.hold(axis, omega, m.s.settle_time);
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.samples.clear();
    m.recording = true;
  }
  m.hold(axis, omega, m.s.measure_time);
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.recording = false;
  }
  return m.slope();
}

std::vector<AxisSample> DdsSwimmerExperiment::recordAxis(const Vec3& axis, double omega, double seconds) {
  Impl& m = *impl_;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.axes.clear();
    m.samples.clear();
    m.recording = true;
  }
  m.hold(axis, omega, seconds);
  std::lock_guard<std::mutex> lock(m.mutex);
  m.recording = false;
  if (m.axes.empty()) throw std::runtime_error("no axis measurements of device '" + m.s.device_id + "'");
  return m.axes;
}

}  // namespace rotamag
