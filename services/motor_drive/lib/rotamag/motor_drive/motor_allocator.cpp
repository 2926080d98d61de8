#include "rotamag/motor_drive/motor_allocator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rotamag/magnet/spin_law.h"

namespace rotamag::motor {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

bool insideBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

// Rotation taking unit a onto unit b by the smallest angle (about a x b; any perpendicular when antiparallel).
Quat minimalRotation(const Vec3& a, const Vec3& b) {
  const double c = std::clamp(a.dot(b), -1.0, 1.0);
  Vec3 n = a.cross(b);
  const double s = n.norm();
  if (s < 1e-12) {
    if (c > 0) return Quat::Identity();
    n = a.unitOrthogonal();
  } else {
    n /= s;
  }
  return Quat(Eigen::AngleAxisd(std::atan2(s, c), n));
}

constexpr double kSnap = 1e-9;  // [m] the servo is on its target below this

}  // namespace

// d/dt of ch.5 eq 3: theta'' = K_hat^2 f f' = -4.5 K_hat^2 (1 + 3 cos^2)^2 sin 2 theta. With u = cos^2 theta the
// extremum of (1 + 3u)^2 * 2 sqrt(u (1 - u)) is at 18 u^2 - 13 u - 1 = 0.
double lawPeakAcceleration(double k_hat) {
  const double u = (13.0 + std::sqrt(169.0 + 72.0)) / 36.0;
  const double h = (1 + 3 * u) * (1 + 3 * u) * 2.0 * std::sqrt(u * (1 - u));
  return 4.5 * k_hat * k_hat * h;
}
double lawPeakRate(double k_hat) { return 8.0 * k_hat; }
double lawGainForMeanRate(double mean_rate) {
  return std::abs(mean_rate) * magnet::spinLawPeriodIntegral() / (2.0 * kPi);
}

void PoseServo::step(double dt, const Vec3& target) {
  if (dt <= 0) return;
  const Vec3 to = target - p_;
  const double d = to.norm();
  Vec3 v_des = Vec3::Zero();
  if (d > 0) {
    // The fastest speed from which braking at a_max in steps of dt still stops within d (v dt per step, v
    // dropping by a dt): v = sqrt(2 a d + (a dt / 2)^2) - a dt / 2; and never past the target in one step.
    const double adt = a_max_ * dt;
    const double brake = std::sqrt(2.0 * a_max_ * d + 0.25 * adt * adt) - 0.5 * adt;
    v_des = to * (std::min({v_max_, brake, d / dt}) / d);
  }
  // |v_new - v| <= a dt, and v_new lies between v and v_des (both within v_max), so |v_new| <= v_max.
  Vec3 dv = v_des - v_;
  const double dvn = dv.norm();
  const double dv_max = a_max_ * dt;
  if (dvn > dv_max) dv *= dv_max / dvn;
  v_ += dv;
  p_ += v_ * dt;
  // On the braking curve the landing step has |v| <= a dt, so the next step stops exactly; land exactly (the
  // safe state is compared exactly) instead of leaving rounding residue.
  if ((target - p_).norm() < kSnap) p_ = target;
}

MotorAllocator::MotorAllocator(const MotorDriveConfig& config)
    : config_(config),
      spin_axis_l_(config.holder_spin_axis.normalized()),
      moment_perp_l_((config.holder_moment_direction - config.holder_moment_direction.dot(spin_axis_l_) * spin_axis_l_)
                         .normalized()),
      servo_(config.max_speed, config.max_acceleration) {
  servo_.reset(config_.retract_position);
  q_ = minimalRotation(spin_axis_l_, config_.initial_rotation_axis.normalized());
  target_p_ = config_.retract_position;
  target_axis_ = rotationAxis();
}

drive::OutputLimits MotorAllocator::outputLimits(int i) const {
  drive::OutputLimits l;
  if (i < kOutOrientation) {
    // Symmetric |value| bound of the core: the box's farthest face (the box itself is the allocator's guard).
    l.max_abs = std::max(std::abs(config_.workspace_min[i]), std::abs(config_.workspace_max[i]));
    l.max_abs_rate = config_.max_speed;  // each component of a velocity within max_speed
    l.quantity = "magnet position";
  } else if (i < kOutSpin) {
    // Unit quaternion components; |dq/dt| = |omega| / 2 for a unit quaternion (the axis turn is the rotation).
    l.max_abs = 1.0 + 1e-9;
    l.max_abs_rate = 0.5 * config_.max_axis_rate * (1.0 + 1e-6) + 1e-9;
    l.quantity = "holder orientation";
  } else {
    l.max_abs = drive::kUnbounded;  // a continuous angle
    l.max_abs_rate = config_.max_spin_rate;
    l.quantity = "spin rate";
  }
  return l;
}

std::string MotorAllocator::validate(const MagnetSetpoint& sp) const {
  if (sp.device_id.size() > kMaxDeviceIdLength)
    return "device_id longer than " + std::to_string(kMaxDeviceIdLength) + " characters";
  if (sp.speed_law > static_cast<uint8_t>(SpeedLaw::kLateralForce))
    return "speed_law " + std::to_string(sp.speed_law) + " unknown (0 constant, 1 ch.5 lateral-force law)";
  if (!sp.enable) return {};  // stop and retract: the pose and spin fields are not used
  if (!sp.position.allFinite()) return "position not finite " + vec(sp.position);
  if (!sp.rotation_axis.allFinite()) return "rotation_axis not finite " + vec(sp.rotation_axis);
  if (!std::isfinite(sp.angular_velocity)) return "angular_velocity not finite";
  if (std::abs(sp.rotation_axis.norm() - 1.0) > kAxisNormTolerance)
    return "rotation_axis not a unit vector (|axis| = " + num(sp.rotation_axis.norm()) + ")";
  if (std::abs(sp.angular_velocity) > config_.max_spin_rate)
    return "|angular_velocity| " + num(std::abs(sp.angular_velocity)) + " rad/s above the motor's max_spin_rate " +
           num(config_.max_spin_rate) + " rad/s";
  if (!insideBox(sp.position, config_.workspace_min, config_.workspace_max))
    return "position " + vec(sp.position) + " m outside the workspace box " + vec(config_.workspace_min) + " .. " +
           vec(config_.workspace_max);
  const double clearance = deviceClearance(config_, sp.position);
  if (clearance < config_.min_clearance)
    return "position " + vec(sp.position) + " m is " + num(clearance) + " m from the device workspace (min_clearance " +
           num(config_.min_clearance) + " m): the magnet must not enter the device's space";
  if (sp.speed_law == static_cast<uint8_t>(SpeedLaw::kLateralForce)) {
    if (sp.device_position_valid && !sp.device_position.allFinite())
      return "device_position not finite " + vec(sp.device_position);
    if (sp.device_position_valid && (sp.device_position - sp.position).norm() < 1e-3)
      return "device_position " + vec(sp.device_position) + " is at the magnet's centre";
    const Vec3 d = sp.device_position_valid ? Vec3((sp.device_position - sp.position).normalized())
                                            : Vec3(config_.law_device_direction.normalized());
    if (std::abs(d.dot(sp.rotation_axis.normalized())) > std::cos(10.0 * kPi / 180.0))
      return "speed_law 1 needs the device direction " + vec(d) +
             " at least 10 deg off the rotation axis (ch.5: the device lies in the spin plane)";
    const double k = lawGainForMeanRate(sp.angular_velocity);
    if (lawPeakRate(k) > config_.max_spin_rate)
      return "speed_law 1 at a mean " + num(std::abs(sp.angular_velocity)) + " rad/s peaks at " + num(lawPeakRate(k)) +
             " rad/s, above max_spin_rate " + num(config_.max_spin_rate) + " rad/s";
    if (lawPeakAcceleration(k) > config_.max_spin_acceleration)
      return "speed_law 1 at a mean " + num(std::abs(sp.angular_velocity)) + " rad/s needs " +
             num(lawPeakAcceleration(k)) + " rad/s^2, above max_spin_acceleration " +
             num(config_.max_spin_acceleration) + " rad/s^2";
  }
  return {};
}

drive::Grant MotorAllocator::apply(const MagnetSetpoint& sp) {
  target_p_ = sp.position;
  target_axis_ = sp.rotation_axis.normalized();
  target_omega_ = sp.angular_velocity;
  law_ = static_cast<SpeedLaw>(sp.speed_law);
  k_hat_ = law_ == SpeedLaw::kLateralForce ? lawGainForMeanRate(sp.angular_velocity) : 0.0;
  law_device_valid_ = sp.device_position_valid;
  law_device_position_ = sp.device_position;
  retracting_ = false;
  return {};
}

void MotorAllocator::rampToZero(double /*within*/) { retracting_ = true; }

void MotorAllocator::clearRequest() {
  target_omega_ = 0;
  k_hat_ = 0;
  law_ = SpeedLaw::kConstant;
  target_p_ = config_.retract_position;
}

void MotorAllocator::halt() {
  omega_ = 0;
  servo_.reset(config_.retract_position);
  retracting_ = true;
}

void MotorAllocator::resumeFrom(const drive::OutputFrame& played) {
  Vec3 p, v;
  for (int i = 0; i < 3; ++i) {
    p[i] = played.value[kOutPosition + i];
    v[i] = played.rate[kOutPosition + i];
  }
  servo_.mutablePosition() = p;
  servo_.mutableVelocity() = v;
  const Quat q(played.value[kOutOrientation], played.value[kOutOrientation + 1], played.value[kOutOrientation + 2],
               played.value[kOutOrientation + 3]);
  if (std::abs(q.norm() - 1.0) < 0.1) q_ = q.normalized();
  phi_ = played.value[kOutSpin];
  omega_ = played.rate[kOutSpin];
}

bool MotorAllocator::atZero() const {
  return omega_ == 0 && servo_.velocity().isZero(0) && servo_.position() == config_.retract_position;
}

double MotorAllocator::lawAngle() const {
  // Spin angle at which the dipole points along the device direction projected onto the spin plane (holder
  // frame), then theta = phi - phi0 (ch.5 fig.2: theta = 0 with M toward the device).
  const Vec3 a = rotationAxis();
  Vec3 d = law_device_valid_ ? Vec3((law_device_position_ - servo_.position()).normalized())
                             : Vec3(config_.law_device_direction.normalized());
  d -= d.dot(a) * a;
  if (d.norm() < 1e-9) return phi_;  // degenerate (validated against for the law); any reference
  const Vec3 d_l = q_.conjugate() * d.normalized();
  const double phi0 = std::atan2(moment_perp_l_.cross(d_l).dot(spin_axis_l_), moment_perp_l_.dot(d_l));
  return phi_ - phi0;
}

double MotorAllocator::spinTarget(double dt) const {
  if (retracting_) {
    // Safe state: spin far above the device's step-out on the way (ch.4 eq 22: the device's moment stands nearly
    // still, the force averaged over a revolution vanishes; a stopped magnet pulls hardest), brake at the retract
    // point. The spin keeps its sense: slewing up does not pass through zero, where the magnet would stand still.
    if (servo_.position() == config_.retract_position) return 0.0;
    return std::copysign(config_.retract_spin_rate, omega_);
  }
  if (law_ != SpeedLaw::kLateralForce) return target_omega_;
  // ch.5 eq 3 about the signed axis: theta' = K_hat (1 + 3 cos^2 theta)^(3/2); even in theta, so the sign of
  // Omega only sets the direction. The rate over the coming step is eq 3 at the step's midpoint (explicit
  // midpoint rule, second order in dt), so the angle follows the law's profile, not just its rate samples.
  const double theta = lawAngle();
  const double mid = theta + 0.5 * dt * std::copysign(magnet::spinLawRate(k_hat_, theta), target_omega_);
  return std::copysign(magnet::spinLawRate(k_hat_, mid), target_omega_);
}

void MotorAllocator::turnAxis(double dt) {
  const Vec3 a = rotationAxis();
  const double angle = std::acos(std::clamp(a.dot(target_axis_), -1.0, 1.0));
  if (angle <= 0) return;
  const double turn = std::min(angle, config_.max_axis_rate * dt);
  Vec3 n = a.cross(target_axis_);
  n = n.norm() > 1e-12 ? n.normalized() : a.unitOrthogonal();
  // Turning the holder about n (perpendicular to the spin axis) turns the spin axis by `turn`, nothing else.
  q_ = (Quat(Eigen::AngleAxisd(turn, n)) * q_).normalized();
}

void MotorAllocator::guardWorkspace() {
  // Last geometric guard: validated targets and the retract point are admissible, but a curved path (a target
  // changed mid-move) could graze the box or the device clearance. Never in the device's space.
  Vec3& p = servo_.mutablePosition();
  Vec3& v = servo_.mutableVelocity();
  bool acted = false;
  for (int i = 0; i < 3; ++i) {
    if (p[i] < config_.workspace_min[i] || p[i] > config_.workspace_max[i]) {
      p[i] = std::clamp(p[i], config_.workspace_min[i], config_.workspace_max[i]);
      v[i] = 0;
      acted = true;
    }
  }
  const Vec3 nearest = p.cwiseMax(config_.device_workspace_min).cwiseMin(config_.device_workspace_max);
  const double dist = (p - nearest).norm();
  if (dist < config_.min_clearance) {
    const Vec3 n = dist > 1e-12 ? Vec3((p - nearest) / dist) : Vec3::UnitZ();
    p = nearest + config_.min_clearance * n;
    const double inward = v.dot(n);
    if (inward < 0) v -= inward * n;
    acted = true;
  }
  if (acted) ++guards_;
}

void MotorAllocator::step(double dt, drive::OutputFrame& out) {
  const Quat q_before = q_;
  if (dt > 0) {
    servo_.step(dt, targetPosition());
    guardWorkspace();
    turnAxis(dt);
    // Spin: the rate slews toward its reference at <= max_spin_acceleration (signed, through zero: no flip of
    // the axis); the angle advances with the new rate.
    const double ref = spinTarget(dt);
    const double dw = config_.max_spin_acceleration * dt;
    omega_ += std::clamp(ref - omega_, -dw, dw);
    phi_ += omega_ * dt;
  }
  out.count = kMotorOutputs;
  for (int i = 0; i < 3; ++i) {
    out.value[kOutPosition + i] = servo_.position()[i];
    out.rate[kOutPosition + i] = servo_.velocity()[i];
  }
  const double qv[4] = {q_.w(), q_.x(), q_.y(), q_.z()};
  const double qb[4] = {q_before.w(), q_before.x(), q_before.y(), q_before.z()};
  for (int i = 0; i < 4; ++i) {
    out.value[kOutOrientation + i] = qv[i];
    out.rate[kOutOrientation + i] = dt > 0 ? (qv[i] - qb[i]) / dt : 0.0;
  }
  out.value[kOutSpin] = phi_;
  out.rate[kOutSpin] = omega_;
}

}  // namespace rotamag::motor
