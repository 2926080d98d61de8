#pragma once
// The motor drive's allocator (the drive core's first seam, rotamag/drive_core/allocator.h): validated magnet
// setpoints -> a pose servo of the magnet centre (speed and acceleration limits, workspace guard), a bounded-rate
// turn of the rotation axis (the holder's orientation), and the spin motor's rate and angle (acceleration
// limit, signed through zero; constant or the ch.5 lateral-force law).
//
// Outputs (OutputFrame, value and rate): 0..2 position x, y, z [m] and velocity [m/s]; 3..6 holder orientation
// quaternion w, x, y, z (world_R_holder) and its time derivative; 7 spin angle [rad] (continuous, not wrapped)
// and spin rate [rad/s]. The holder spins the magnet about config.holder_spin_axis, so the world rotation axis
// is orientation * holder_spin_axis, and the dipole is orientation * Rot(holder_spin_axis, spin angle) * m_hat
// (ch.4 eq 3's m_a; the plant's RotatingDipoleSource).
//
// Zero = the safe state: spin rate 0 at the retract point, standing still ("a stopped magnet pulls hardest":
// ch.4, the force-safety paragraph after eq 21 - increase the separation distance). Const model (the config)
// apart from the mutable reference (pose, orientation, spin).
#include <cstdint>
#include <string>

#include "rotamag/drive_core/allocator.h"
#include "rotamag/motor_drive/magnet_setpoint.h"
#include "rotamag/motor_drive/motor_config.h"

namespace rotamag::motor {

inline constexpr int kMotorOutputs = 8;
inline constexpr int kOutPosition = 0;     // 0, 1, 2
inline constexpr int kOutOrientation = 3;  // 3, 4, 5, 6 (w, x, y, z)
inline constexpr int kOutSpin = 7;

// The ch.5 law's K_hat for a mean spin rate |omega| [rad/s]: the law's mean frequency is K_hat / I with
// I = spinLawPeriodIntegral() (ch.5 eq 3), so K_hat = |omega| I / (2 pi).
double lawGainForMeanRate(double mean_rate);
// The law's peak rate 8 K_hat (at cos^2 theta = 1) and peak acceleration max |d2theta/dt2| =
// 4.5 K_hat^2 max((1 + 3 cos^2)^2 |sin 2 theta|) (d/dt of eq 3).
double lawPeakRate(double k_hat);
double lawPeakAcceleration(double k_hat);

// A pose servo for one point: moves toward a target at |v| <= max_speed and |dv/dt| <= max_acceleration,
// braking so that it stops on the target (discrete braking curve, so it does not overshoot at the loop rate).
class PoseServo {
 public:
  PoseServo(double max_speed, double max_acceleration) : v_max_(max_speed), a_max_(max_acceleration) {}
  void reset(const Vec3& p) {
    p_ = p;
    v_.setZero();
  }
  void step(double dt, const Vec3& target);
  void stop() { v_.setZero(); }
  const Vec3& position() const { return p_; }
  const Vec3& velocity() const { return v_; }
  Vec3& mutablePosition() { return p_; }
  Vec3& mutableVelocity() { return v_; }

 private:
  double v_max_, a_max_;
  Vec3 p_ = Vec3::Zero();
  Vec3 v_ = Vec3::Zero();
};

class MotorAllocator : public drive::SetpointAllocator<MagnetSetpoint> {
 public:
  // `config` must be valid (validate()) and outlive this object. Starts at the retract point, not spinning.
  explicit MotorAllocator(const MotorDriveConfig& config);

  int outputCount() const override { return kMotorOutputs; }
  drive::OutputLimits outputLimits(int i) const override;
  void step(double dt, drive::OutputFrame& out) override;
  // Retract and stop spinning, within the configured limits (they are the motor's and the arm's: `within` is
  // not a reason to exceed them; shutdown_ramp_time is validated to cover the worst case instead).
  void rampToZero(double within) override;
  void clearRequest() override;
  // Fault: the spin stops at once and the command is the port's zero (the retract point, no spin); the arm's
  // own controller takes the jump to the retract point under its limits.
  void halt() override;
  bool atZero() const override;
  // Streamed output: the pose servo, axis turn and spin stepped on a copy (docs/drive.md "Streamed output").
  int lookahead(double period, int count, drive::OutputSchedule& out) const override {
    return drive::lookaheadByCopy(*this, period, count, out);
  }
  // The schedule ran out while the drive stalled: the arm and motor went on with the safe motion (towards the
  // retract point, spinning at the last rate); the reference continues from there (pose, velocity, spin).
  void resumeFrom(const drive::OutputFrame& played) override;

  std::string validate(const MagnetSetpoint& sp) const override;
  bool enables(const MagnetSetpoint& sp) const override { return sp.enable; }
  drive::Grant apply(const MagnetSetpoint& sp) override;

  // Present reference.
  const Vec3& position() const { return servo_.position(); }
  const Vec3& velocity() const { return servo_.velocity(); }
  const Quat& orientation() const { return q_; }
  Vec3 rotationAxis() const { return q_ * spin_axis_l_; }
  double spinAngle() const { return phi_; }
  double spinRate() const { return omega_; }
  // ch.5's theta: the angle of the dipole from the device direction, about the rotation axis.
  double lawAngle() const;
  // Target.
  const Vec3& targetPosition() const { return retracting_ ? config_.retract_position : target_p_; }
  const Vec3& targetAxis() const { return target_axis_; }
  double requestedSpinRate() const { return target_omega_; }
  SpeedLaw speedLaw() const { return retracting_ ? SpeedLaw::kConstant : law_; }
  double lawGain() const { return k_hat_; }
  bool retracting() const { return retracting_; }
  uint64_t workspaceGuards() const { return guards_; }

 private:
  void turnAxis(double dt);
  void guardWorkspace();
  double spinTarget(double dt) const;  // rate reference over the coming step

  const MotorDriveConfig& config_;
  const Vec3 spin_axis_l_;    // holder frame, unit
  bool law_device_valid_ = false;       // the law's reference: the device's position (from the setpoint) ...
  Vec3 law_device_position_ = Vec3::Zero();  // ... or, without one, the configured device direction
  const Vec3 moment_perp_l_;  // holder frame, unit, perpendicular to spin_axis_l_
  PoseServo servo_;
  Quat q_ = Quat::Identity();
  double phi_ = 0;
  double omega_ = 0;
  bool retracting_ = true;
  Vec3 target_p_;
  Vec3 target_axis_;
  double target_omega_ = 0;
  SpeedLaw law_ = SpeedLaw::kConstant;
  double k_hat_ = 0;
  uint64_t guards_ = 0;
};

}  // namespace rotamag::motor
