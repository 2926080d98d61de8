#include "rotamag/plant/plant_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "rotamag/device/device_types.h"
#include "rotamag/magnet/dipole_field.h"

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
  if (config_.container.present) {
    container_ = contact::Container{config_.container.min, config_.container.max};
    walls_ = container_->walls();
    if (!floor_.present) {  // the container's bottom is the floor rolling devices roll on
      floor_.present = true;
      floor_.point = Vec3(0.0, 0.0, config_.container.min.z());
    }
  }
  for (const auto& d : devices_) {
    hulls_.push_back(contact::deviceHull(*d));
    rolls_on_floor_.push_back(d->type() == DeviceType::kRollingSphere || d->type() == DeviceType::kRollingCylinder);
  }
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
  const std::size_t n = devices_.size();
  ws.R.resize(n);
  ws.magnet_moment.resize(n);
  ws.loads.resize(n);
  ws.hulls.resize(n);
  const std::size_t max_contacts = 12 * n + n * (n - 1) / 2;
  ws.contacts.reserve(max_contacts);
  ws.solver.reserve(static_cast<int>(n), static_cast<int>(max_contacts));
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
  deviceDerivative(t, Vec3(y[0], y[1], y[2]), y + kChannels, in, ws, ydot + kChannels);
}

void PlantModel::deviceDerivative(double t, const Vec3& currents, const double* y_dev, const PlantInputs& in,
                                  PlantWorkspace& ws, double* ydot_dev) const {
  // Device k's 7 states at y_dev + 7k (the full state's layout without the currents).
  // The coil source's state is the coil currents; the other sources hold their configured state.
  if (ws.coil_source >= 0)
    static_cast<field::CoilFieldSource&>(ws.sources.source(ws.coil_source)).setCurrents(currents);
  // The commanded magnet at this very time t (spin angle interpolated at the commanded rate).
  if (ws.magnet_source >= 0)
    static_cast<field::RotatingDipoleSource&>(ws.sources.source(ws.magnet_source))
        .setState(magnetAt(in.magnet, t).state);

  const int n = deviceCount();
  // Pose and dipole of every device first: each magnet also sees the others' dipole fields.
  for (int k = 0; k < n; ++k) {
    const device::BodyDynamics& d = devices_[k]->dynamics();
    const double* s = y_dev + kDeviceStates * k;
    ws.R[k] = Quat(s[3], s[4], s[5], s[6]).normalized().toRotationMatrix();  // world_R_helix
    ws.loads[k].origin = Vec3(s[0], s[1], s[2]);
    ws.magnet_moment[k] = ws.R[k] * d.dipole;
    ws.devices[k].magnet_position = ws.loads[k].origin + ws.R[k] * d.magnet_offset;
  }
  for (int k = 0; k < n; ++k) {
    const device::BodyDynamics& d = devices_[k]->dynamics();
    const Mat3& R = ws.R[k];
    // Field and gradient of every source at the magnet centre O_m = O_h + k (coils: exact Biot-Savart).
    const Vec3 k_w = R * d.magnet_offset;
    const Vec3& pm = ws.devices[k].magnet_position;
    FieldSample fs = ws.sources.sample(pm);
    // Dipole-dipole interaction (docs/physics.md "Several devices"): the other magnets as point dipoles.
    if (config_.interaction.magnetic)
      for (int j = 0; j < n; ++j) {
        if (j == k) continue;
        const Vec3 r = pm - ws.devices[j].magnet_position;
        if (!(r.squaredNorm() > 1e-18)) continue;  // coincident centres (contact keeps them apart)
        fs.b += magnet::dipoleFieldB(ws.magnet_moment[j], r);
        fs.grad += magnet::dipoleFieldGradientB(ws.magnet_moment[j], r);
      }
    const Vec3& m_w = ws.magnet_moment[k];
    const Vec3 tau_mag = m_w.cross(fs.b);                  // tau = m x B
    const Vec3 f_mag = fs.grad.transpose() * m_w;           // F = grad(m . B): F_j = m_i dB_i/dx_j
    // Non-fluidic wrench about O_h (seed ch.2 eq 35: f, tau are the non-fluidic loads).
    ws.loads[k].force = f_mag + d.net_weight;
    ws.loads[k].torque = tau_mag + k_w.cross(f_mag) + (R * d.com_offset).cross(d.net_weight);
    DeviceOutputs& o = ws.devices[k];
    o.magnetic_torque = tau_mag;
    o.magnetic_force = f_mag;
    o.field = fs.b;
    o.contact_force.setZero();
  }

  // Contact with the container's walls and between devices (unilateral constraint forces, contact_solver.h).
  ws.contacts.clear();
  if (container_ || (config_.interaction.contact && n > 1)) {
    for (int k = 0; k < n; ++k) ws.hulls[k] = contact::placeHull(hulls_[k], ws.loads[k].origin, ws.R[k]);
    if (container_)
      for (int k = 0; k < n; ++k)
        for (int w = 0; w < 6; ++w)
          if (!(w == contact::Container::kFloor && rolls_on_floor_[k]))
            contact::wallContacts(k, ws.hulls[k], walls_[w], ws.contacts);
    if (config_.interaction.contact)
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) contact::pairContact(a, ws.hulls[a], b, ws.hulls[b], ws.contacts);
  }
  ws.active_contacts = 0;
  if (!ws.contacts.empty()) {
    for (int k = 0; k < n; ++k) ws.devices[k].contact_force = -ws.loads[k].force;
    ws.active_contacts = ws.solver.solve(
        ws.contacts, ws.loads,
        [&](int k, const Vec3& f, const Vec3& t) { return worldTwist(k, ws.R[k], ws.loads[k].origin, f, t); },
        kContactRelaxation);
    for (int k = 0; k < n; ++k) ws.devices[k].contact_force += ws.loads[k].force;
  }

  for (int k = 0; k < n; ++k) {
    const double* s = y_dev + kDeviceStates * k;
    double* ds = ydot_dev + kDeviceStates * k;
    const double qw = s[3], qx = s[4], qy = s[5], qz = s[6];
    const double n2 = qw * qw + qx * qx + qy * qy + qz * qz;
    const Mat3& R = ws.R[k];
    // Low-Reynolds motion from the device type: by default [v; omega]_h = [A B; B^T C]^-1 [f; tau]_h; a type with
    // a contact model (rolling_sphere) rolls on the floor; in a lumen its wall is the support (seed ch.4 sec.III).
    const contact::BodyTwist tw = worldTwist(k, R, ws.loads[k].origin, ws.loads[k].force, ws.loads[k].torque);
    const Vec3 w_h = R.transpose() * tw.omega;
    const double wx = w_h.x(), wy = w_h.y(), wz = w_h.z();

    ds[0] = tw.v.x();
    ds[1] = tw.v.y();
    ds[2] = tw.v.z();
    // q' = 1/2 q (x) (0, omega_h)  (body rates), minus the norm-drift correction.
    const double lam = kQuaternionStabilization * (n2 - 1.0);
    ds[3] = 0.5 * (-qx * wx - qy * wy - qz * wz) - lam * qw;
    ds[4] = 0.5 * (qw * wx + qy * wz - qz * wy) - lam * qx;
    ds[5] = 0.5 * (qw * wy - qx * wz + qz * wx) - lam * qy;
    ds[6] = 0.5 * (qw * wz + qx * wy - qy * wx) - lam * qz;

    DeviceOutputs& o = ws.devices[k];
    o.velocity = tw.v;
    o.angular_velocity = tw.omega;
    device::BodyLoads loads;
    loads.R = R;
    loads.position = ws.loads[k].origin;
    loads.force = ws.loads[k].force;
    loads.torque = ws.loads[k].torque;
    o.on_floor = lumen_ ? devices_[k]->onLumenWall(loads, *lumen_)
                        : floor_.present && devices_[k]->onSupport(loads, floor_);
  }
}

bool PlantModel::contactWithin(const PlantWorkspace& ws, const std::vector<double>& reach,
                               std::vector<contact::Contact>& scratch) const {
  const int n = deviceCount();
  if (!container_ && !(config_.interaction.contact && n > 1)) return false;
  scratch.clear();
  for (int k = 0; k < n; ++k) {
    const contact::WorldCapsule hull = contact::placeHull(hulls_[k], ws.loads[k].origin, ws.R[k]);
    const double band = contact::kContactBand + reach[k];
    if (container_)
      for (int w = 0; w < 6; ++w)
        if (!(w == contact::Container::kFloor && rolls_on_floor_[k]))
          contact::wallContacts(k, hull, walls_[w], scratch, band);
    if (config_.interaction.contact)
      for (int b = k + 1; b < n; ++b)
        contact::pairContact(k, hull, b, contact::placeHull(hulls_[b], ws.loads[b].origin, ws.R[b]), scratch,
                             band + reach[b]);
  }
  return !scratch.empty();
}

contact::BodyTwist PlantModel::worldTwist(int k, const Mat3& R, const Vec3& p, const Vec3& force,
                                          const Vec3& torque) const {
  device::BodyLoads loads;
  loads.R = R;
  loads.position = p;
  loads.force = force;
  loads.torque = torque;
  const Vec6 twist_h = lumen_ ? devices_[k]->bodyTwistInLumen(loads, *lumen_) : devices_[k]->bodyTwist(loads, floor_);
  return contact::BodyTwist{R * twist_h.head<3>(), R * twist_h.tail<3>()};
}

}  // namespace rotamag::plant
