#include "rotamag/plant/plant_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "rotamag/device/device_types.h"

namespace rotamag::plant {

MagnetSnapshot magnetAt(const MagnetInput& in, double t) {
  MagnetSnapshot m;
  if (in.schedule && in.enabled) {
    drive::OutputFrame f;
    m.stale = drive::playSchedule(*in.schedule, in.safe, t, f) != drive::PlaybackPhase::kPlaying;
    m.state.position = Vec3(f.value[0], f.value[1], f.value[2]);
    const Quat q(f.value[3], f.value[4], f.value[5], f.value[6]);
    m.state.orientation = q.norm() > 0.5 ? q.normalized() : in.orientation;
    m.state.spin_angle = f.value[7];
    m.spin_rate = f.rate[7];
    return m;
  }
  m.state.position = in.position;
  m.state.orientation = in.orientation;
  double age = t - in.t_sample;
  if (age < 0.0) age = 0.0;
  m.stale = in.received && age > kMaxCommandExtrapolation;
  if (age > kMaxCommandExtrapolation) age = kMaxCommandExtrapolation;  // then held
  const double rate = in.enabled ? in.spin_rate : 0.0;
  m.state.spin_angle = in.spin_angle + rate * age;  // interpolated between kHz commands (ch.4: omega_a)
  m.spin_rate = m.stale ? 0.0 : rate;
  return m;
}

drive::PlaybackPhase playCoilSchedule(const CoilSchedule& s, double t,
                                      std::array<ChannelCommand, CoilSystem::kChannels>& out) {
  drive::OutputFrame f;
  const drive::PlaybackPhase phase = drive::playSchedule(s.schedule, s.safe, t, f);
  for (int c = 0; c < CoilSystem::kChannels; ++c) out[c] = ChannelCommand{f.value[c], f.rate[c], t};
  return phase;
}

PlantModel::PlantModel(PlantConfig config) : config_(std::move(config)) {
  validate(config_);
  for (int c = 0; c < kChannels; ++c)
    amplifiers_[c] = AmplifierChannel::make(config_.coils.system.pair(c), config_.coils.amplifiers[c],
                                            config_.amplifier);
  // Each device's model from the device-type registry (the file's `type:`).
  DeviceEnvironment env;
  env.fluid = config_.fluid;
  env.gravity = config_.gravity;
  devices_.reserve(config_.devices.size());
  for (const DevicePlacement& p : config_.devices) devices_.push_back(device::makeDeviceModel(p.spec, env));
  // The applied field: every configured source (default: the coils alone).
  for (const FieldSourceConfig& f : config_.field_sources) {
    if (f.kind == FieldSourceConfig::Kind::kCoils)
      coil_source_ = sources_.add(std::make_unique<field::CoilFieldSource>(config_.coils.system));
    else if (f.commanded)
      magnet_source_ = sources_.add(std::make_unique<field::RotatingDipoleSource>(f.magnet, f.state));
    else
      sources_.add(std::make_unique<field::RotatingDipoleSource>(f.magnet, f.state));
  }
  floor_.present = config_.floor.present;
  floor_.point = Vec3(0.0, 0.0, config_.floor.height);
  floor_.normal = Vec3::UnitZ();
  if (config_.lumen.present) lumen_ = std::make_shared<const device::Lumen>(makeLumen(config_.lumen));
}

const field::RotatingDipoleSource* PlantModel::commandedMagnet() const {
  if (magnet_source_ < 0) return nullptr;
  return &static_cast<const field::RotatingDipoleSource&>(sources_.source(magnet_source_));
}

MagnetInput PlantModel::initialMagnetInput() const {
  MagnetInput in;
  if (const field::RotatingDipoleSource* m = commandedMagnet()) {
    in.position = m->state().position;
    in.orientation = m->state().orientation;
    in.spin_angle = m->state().spin_angle;
  }
  return in;
}

int PlantModel::deviceIndex(const std::string& device_id) const {
  for (int k = 0; k < deviceCount(); ++k)
    if (devices_[k]->deviceId() == device_id) return k;
  return -1;
}

const device::HelicalSwimmerModel& PlantModel::swimmer(int k) const {
  const auto* s = dynamic_cast<const device::HelicalSwimmerModel*>(devices_[k].get());
  if (!s) throw std::logic_error("plant: device " + devices_[k]->deviceId() + " is not a helical_swimmer");
  return *s;
}

PlantWorkspace PlantModel::makeWorkspace() const {
  PlantWorkspace ws;
  ws.devices.resize(devices_.size());
  ws.sources = sources_;
  ws.coil_source = coil_source_;
  ws.magnet_source = magnet_source_;
  return ws;
}

Quat PlantModel::initialOrientation(const Vec3& axis, double roll) {
  const Quat align = Quat::FromTwoVectors(Vec3::UnitX(), axis.normalized());
  return (align * Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()))).normalized();
}

void PlantModel::initialState(double* y) const {
  for (int c = 0; c < kChannels; ++c) y[c] = 0.0;
  for (int k = 0; k < deviceCount(); ++k) {
    const DevicePlacement& p = config_.devices[k];
    double* s = y + deviceOffset(k);
    const Quat q = initialOrientation(p.initial_axis, p.initial_roll);
    s[0] = p.initial_position.x();
    s[1] = p.initial_position.y();
    s[2] = p.initial_position.z();
    s[3] = q.w();
    s[4] = q.x();
    s[5] = q.y();
    s[6] = q.z();
  }
}

void PlantModel::absoluteTolerances(double* atol) const {
  const IntegrationConfig& i = config_.integration;
  for (int c = 0; c < kChannels; ++c) atol[c] = i.atol_current;
  for (int k = 0; k < deviceCount(); ++k) {
    double* a = atol + deviceOffset(k);
    for (int j = 0; j < 3; ++j) a[j] = i.atol_position;
    for (int j = 3; j < 7; ++j) a[j] = i.atol_quaternion;
  }
}

double PlantModel::amplifierWatchdogTrip(const PlantInputs& in) const {
  const double timeout = config_.amplifier.command_timeout;
  if (!(timeout > 0.0)) return std::numeric_limits<double>::infinity();
  return in.command[0].t_sample + timeout;  // every command (plain or streamed) stamps its arrival here
}

void PlantModel::derivative(double t, const double* y, const PlantInputs& in, PlantWorkspace& ws,
                            double* ydot) const {
  // Amplifiers and coils (seed ch.2 sec.4.1): current servo into L di/dt = V - R i.
  std::array<ChannelCommand, kChannels> played;
  const std::array<ChannelCommand, kChannels>* command = &in.command;
  if (in.schedule.active) {
    playCoilSchedule(in.schedule, t, played);  // the streamed schedule at this very time
    command = &played;
  }
  const bool enabled = in.enabled && !amplifierWatchdogTripped(in, t);
  for (int c = 0; c < kChannels; ++c) {
    const ServoOutput so = servo(amplifiers_[c], (*command)[c], enabled, in.current_limit[c], t, y[c]);
    ws.servo[c] = so;
    ydot[c] = coilCurrentRate(amplifiers_[c], so.voltage, y[c]);
  }
  // The coil source's state is the integrated currents; the other sources hold their configured state.
  if (ws.coil_source >= 0)
    static_cast<field::CoilFieldSource&>(ws.sources.source(ws.coil_source)).setCurrents(Vec3(y[0], y[1], y[2]));
  // The commanded magnet at this very time t (spin angle interpolated at the commanded rate).
  if (ws.magnet_source >= 0)
    static_cast<field::RotatingDipoleSource&>(ws.sources.source(ws.magnet_source))
        .setState(magnetAt(in.magnet, t).state);

  for (int k = 0; k < deviceCount(); ++k) {
    const device::BodyDynamics& d = devices_[k]->dynamics();
    const double* s = y + deviceOffset(k);
    double* ds = ydot + deviceOffset(k);
    const Vec3 p(s[0], s[1], s[2]);
    const double qw = s[3], qx = s[4], qy = s[5], qz = s[6];
    const double n2 = qw * qw + qx * qx + qy * qy + qz * qz;
    const Mat3 R = Quat(qw, qx, qy, qz).normalized().toRotationMatrix();  // world_R_helix

    // Field and gradient of every source at the magnet centre O_m = O_h + k (coils: exact Biot-Savart).
    const Vec3 k_w = R * d.magnet_offset;
    const Vec3 pm = p + k_w;
    const FieldSample fs = ws.sources.sample(pm);
    const Vec3 m_w = R * d.dipole;
    const Vec3 tau_mag = m_w.cross(fs.b);                  // tau = m x B
    const Vec3 f_mag = fs.grad.transpose() * m_w;           // F = grad(m . B): F_j = m_i dB_i/dx_j

    // Non-fluidic wrench about O_h (seed ch.2 eq 35: f, tau are the non-fluidic loads).
    const Vec3 f_w = f_mag + d.net_weight;
    const Vec3 tau_w = tau_mag + k_w.cross(f_mag) + (R * d.com_offset).cross(d.net_weight);
    // Low-Reynolds motion from the device type: by default [v; omega]_h = [A B; B^T C]^-1 [f; tau]_h; a type with
    // a contact model (rolling_sphere) rolls on the floor.
    device::BodyLoads loads;
    loads.R = R;
    loads.position = p;
    loads.force = f_w;
    loads.torque = tau_w;
    // In a lumen its wall is the support (seed ch.4 sec.III).
    const Vec6 twist_h = lumen_ ? devices_[k]->bodyTwistInLumen(loads, *lumen_) : devices_[k]->bodyTwist(loads, floor_);
    const Vec3 v_w = R * twist_h.head<3>();
    const double wx = twist_h[3], wy = twist_h[4], wz = twist_h[5];

    ds[0] = v_w.x();
    ds[1] = v_w.y();
    ds[2] = v_w.z();
    // q' = 1/2 q (x) (0, omega_h)  (body rates), minus the norm-drift correction.
    const double lam = kQuaternionStabilization * (n2 - 1.0);
    ds[3] = 0.5 * (-qx * wx - qy * wy - qz * wz) - lam * qw;
    ds[4] = 0.5 * (qw * wx + qy * wz - qz * wy) - lam * qx;
    ds[5] = 0.5 * (qw * wy - qx * wz + qz * wx) - lam * qy;
    ds[6] = 0.5 * (qw * wz + qx * wy - qy * wx) - lam * qz;

    DeviceOutputs& o = ws.devices[k];
    o.velocity = v_w;
    o.angular_velocity = R * twist_h.tail<3>();
    o.magnetic_torque = tau_mag;
    o.magnetic_force = f_mag;
    o.field = fs.b;
    o.magnet_position = pm;
    o.on_floor = lumen_ ? devices_[k]->onLumenWall(loads, *lumen_)
                        : floor_.present && devices_[k]->onSupport(loads, floor_);
  }
}

}  // namespace rotamag::plant
