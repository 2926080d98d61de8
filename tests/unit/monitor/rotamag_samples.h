#pragma once
// Known samples of every rotamag IDL topic type, filled through the generated C++ types, each with the JSON
// `rotamag echo` must print for it (built here, field by field, independently of the decoder). Values are
// distinct per field (a swapped or misaligned field cannot match) and exercise the awkward cases: doubles
// that need 17 digits, negative 64-bit, unsigned above 2^63, strings at their bound, empty and full-ish
// sequences, sequences of structs with strings (Health.counters), enums at non-zero values. Shared by
// unit_dds (decoder against the generated serializer) and the echo integration test.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/clockPubSubTypes.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/commonPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/healthPubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "rotamag/msg/operatorPubSubTypes.h"

namespace rotamag::testing::samples {

using nlohmann::json;
namespace msg = rotamag::msg;

// Distinct values, a new one per call.
struct Gen {
  int k = 0;
  double d() { ++k; return (k % 2 ? 1.0 : -1.0) * (k / 7.0 + 1e-3 / 3.0); }
  int64_t i64() { ++k; return -1234567890123456789LL + k * 1000003LL; }
  uint64_t u64() { ++k; return 18446744073709551000ULL - static_cast<uint64_t>(k); }
  uint32_t u32() { ++k; return 4000000000u + static_cast<uint32_t>(k); }
  int32_t i32() { ++k; return -2000000000 + k; }
  bool b() { ++k; return k % 2 == 0; }
  // Every other string is exactly at its bound.
  std::string s(size_t bound) {
    ++k;
    std::string v = "s" + std::to_string(k) + "_";
    const size_t n = k % 2 ? bound : bound / 2;
    while (v.size() < n) v += static_cast<char>('a' + (v.size() + k) % 26);
    return v.substr(0, n);
  }
  template <size_t N> std::array<double, N> arr() {
    std::array<double, N> a;
    for (auto& x : a) x = d();
    return a;
  }
};

#define ROTAMAG_F(obj, j, field, expr) \
  do {                                 \
    auto v_ = (expr);                  \
    (obj).field() = v_;                \
    (j)[#field] = v_;                  \
  } while (0)
#define ROTAMAG_E(obj, j, field, literal) \
  do {                                    \
    (obj).field() = msg::literal;         \
    (j)[#field] = #literal;               \
  } while (0)

inline json header(msg::SampleHeader& h, Gen& g) {
  json j;
  ROTAMAG_F(h, j, stamp_ns, g.i64());
  ROTAMAG_F(h, j, seq, g.u64());
  ROTAMAG_F(h, j, frame_id, g.s(32));
  return j;
}
inline json vec3(msg::Vector3& v, Gen& g) {
  json j;
  ROTAMAG_F(v, j, x, g.d());
  ROTAMAG_F(v, j, y, g.d());
  ROTAMAG_F(v, j, z, g.d());
  return j;
}
inline json quat(msg::Quaternion& q, Gen& g) {
  json j;
  ROTAMAG_F(q, j, w, g.d());
  ROTAMAG_F(q, j, x, g.d());
  ROTAMAG_F(q, j, y, g.d());
  ROTAMAG_F(q, j, z, g.d());
  return j;
}

inline json fill(msg::CameraFrame& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, camera_id, g.s(32));
  ROTAMAG_F(s, j, width, g.u32());
  ROTAMAG_F(s, j, height, g.u32());
  ROTAMAG_F(s, j, encoding, g.s(16));
  ROTAMAG_F(s, j, exposure_time, g.d());
  std::vector<uint8_t> data;  // a full 640x480 mono8 frame (307 kB: fragmented on the wire)
  for (int i = 0; i < 640 * 480; ++i) data.push_back(static_cast<uint8_t>((i * 37 + i / 640 + g.k) & 0xff));
  ROTAMAG_F(s, j, data, data);
  return j;
}
inline json fill(msg::CameraCalibration& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, camera_id, g.s(32));
  ROTAMAG_F(s, j, width, g.u32());
  ROTAMAG_F(s, j, height, g.u32());
  ROTAMAG_F(s, j, camera_matrix, g.arr<9>());
  ROTAMAG_F(s, j, distortion, g.arr<5>());
  ROTAMAG_F(s, j, rotation, g.arr<9>());
  ROTAMAG_F(s, j, translation, g.arr<3>());
  return j;
}
inline json topicCounts(std::vector<msg::TopicCount>& v, Gen& g, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) {
    msg::TopicCount c;
    json j;
    ROTAMAG_F(c, j, topic, g.s(64));
    ROTAMAG_F(c, j, count, g.u64());
    v.push_back(c);
    a.push_back(j);
  }
  return a;
}
inline json fill(msg::SimTick& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, tick, g.u64());
  ROTAMAG_F(s, j, time_ns, g.i64());
  ROTAMAG_F(s, j, grant_ns, g.i64());
  j["written"] = topicCounts(s.written(), g, 5);
  return j;
}
inline json fill(msg::SimAck& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, participant, g.s(64));
  ROTAMAG_F(s, j, incarnation, g.u64());
  ROTAMAG_F(s, j, tick, g.u64());
  ROTAMAG_F(s, j, leaving, true);
  j["written"] = topicCounts(s.written(), g, 0);  // an empty sequence of structs
  return j;
}
inline json fill(msg::RotatingFieldSetpoint& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  j["axis"] = vec3(s.axis(), g);
  ROTAMAG_F(s, j, angular_velocity, g.d());
  ROTAMAG_F(s, j, magnitude, g.d());
  j["phase_reference"] = vec3(s.phase_reference(), g);
  ROTAMAG_F(s, j, enable, true);
  ROTAMAG_F(s, j, source_frame_stamp_ns, g.i64());  // 8-byte aligned right after a boolean
  return j;
}
inline json fill(msg::DriveControl& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, enable, true);
  ROTAMAG_F(s, j, reason, g.s(64));  // 4-byte aligned right after a boolean
  ROTAMAG_F(s, j, command_id, g.u64());  // 8-byte aligned after a string
  return j;
}
inline json fill(msg::CoilCommand& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, current, g.arr<3>());
  ROTAMAG_F(s, j, current_rate, g.arr<3>());
  ROTAMAG_F(s, j, enabled, true);
  ROTAMAG_F(s, j, source_frame_stamp_ns, g.i64());
  ROTAMAG_F(s, j, schedule_period, g.d());
  ROTAMAG_F(s, j, safe_ramp_time, g.d());
  j["schedule"] = json::array();
  for (int i = 0; i < 7; ++i) {
    msg::CoilSample c;
    json cj;
    ROTAMAG_F(c, cj, current, g.arr<3>());
    ROTAMAG_F(c, cj, current_rate, g.arr<3>());
    s.schedule().push_back(c);
    j["schedule"].push_back(cj);
  }
  return j;
}
inline json fill(msg::CoilState& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, sim_time, g.d());
  ROTAMAG_F(s, j, current, g.arr<3>());
  ROTAMAG_F(s, j, voltage, g.arr<3>());
  j["field_at_center"] = vec3(s.field_at_center(), g);
  ROTAMAG_F(s, j, fault_flags, g.u32());
  return j;
}
inline json fill(msg::DriveStatus& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_E(s, j, mode, DRIVE_WATCHDOG);
  j["axis"] = vec3(s.axis(), g);  // 8-byte aligned after a 4-byte enum
  ROTAMAG_F(s, j, angular_velocity, g.d());
  ROTAMAG_F(s, j, magnitude, g.d());
  ROTAMAG_F(s, j, requested_magnitude, g.d());
  ROTAMAG_F(s, j, limit_scale, g.d());
  ROTAMAG_F(s, j, phase, g.d());
  ROTAMAG_F(s, j, current, g.arr<3>());
  ROTAMAG_F(s, j, rejected_setpoints, g.u64());
  ROTAMAG_F(s, j, last_error, g.s(128));
  return j;
}
inline json fill(msg::VelocityCommand& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  j["velocity"] = vec3(s.velocity(), g);
  ROTAMAG_F(s, j, command_id, g.u64());
  ROTAMAG_F(s, j, timeout, g.d());
  return j;
}
inline json fill(msg::PositionGoal& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  j["waypoints"] = json::array();
  for (int i = 0; i < 4; ++i) {
    msg::Waypoint w;
    json wj;
    wj["position"] = vec3(w.position(), g);
    ROTAMAG_F(w, wj, speed, g.d());
    s.waypoints().push_back(w);
    j["waypoints"].push_back(wj);
  }
  ROTAMAG_F(s, j, tolerance, g.d());
  ROTAMAG_F(s, j, hold_last, true);
  ROTAMAG_F(s, j, command_id, g.u64());  // 8-byte aligned right after a boolean
  return j;
}
inline json fill(msg::PlannerStatus& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  ROTAMAG_E(s, j, mode, PLANNER_STOPPED);
  j["requested_velocity"] = vec3(s.requested_velocity(), g);
  j["commanded_velocity"] = vec3(s.commanded_velocity(), g);
  j["axis"] = vec3(s.axis(), g);
  ROTAMAG_F(s, j, omega, g.d());
  ROTAMAG_F(s, j, omega_unlimited, g.d());
  ROTAMAG_F(s, j, step_out_limited, true);
  j["position_error"] = vec3(s.position_error(), g);
  ROTAMAG_F(s, j, note, g.s(64));
  return j;
}
inline json fill(msg::DeviceState& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, sim_time, g.d());
  ROTAMAG_F(s, j, device_id, g.s(32));
  j["position"] = vec3(s.position(), g);
  j["orientation"] = quat(s.orientation(), g);
  j["velocity"] = vec3(s.velocity(), g);
  j["angular_velocity"] = vec3(s.angular_velocity(), g);
  j["magnetic_torque"] = vec3(s.magnetic_torque(), g);
  j["magnetic_force"] = vec3(s.magnetic_force(), g);
  return j;
}
inline json fill(msg::DevicePose& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, frame_stamp_ns, g.i64());
  ROTAMAG_F(s, j, processing_latency, g.d());
  ROTAMAG_F(s, j, device_id, g.s(32));
  ROTAMAG_F(s, j, track_id, g.u32());
  j["position"] = vec3(s.position(), g);  // 8-byte aligned after a uint32
  ROTAMAG_F(s, j, position_covariance, g.arr<9>());
  j["axis"] = vec3(s.axis(), g);
  ROTAMAG_F(s, j, axis_covariance, g.arr<9>());
  ROTAMAG_F(s, j, axis_valid, true);
  ROTAMAG_F(s, j, confidence, g.d());
  return j;
}
inline json fill(msg::Health& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, service, g.s(48));
  ROTAMAG_F(s, j, pid, g.u32());
  ROTAMAG_E(s, j, state, HEALTH_DEGRADED);
  j["counters"] = json::array();
  for (int i = 0; i < 3; ++i) {
    msg::Counter c;
    json cj;
    ROTAMAG_F(c, cj, name, g.s(48));
    ROTAMAG_F(c, cj, value, g.u64());
    s.counters().push_back(c);
    j["counters"].push_back(cj);
  }
  ROTAMAG_F(s, j, error_count, g.u64());
  ROTAMAG_F(s, j, last_error, g.s(256));
  return j;
}
inline json fill(msg::MagnetSetpoint& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  j["position"] = vec3(s.position(), g);
  j["rotation_axis"] = vec3(s.rotation_axis(), g);
  ROTAMAG_F(s, j, angular_velocity, g.d());
  ROTAMAG_E(s, j, speed_law, SPEED_LAW_LATERAL_FORCE);
  j["device_position"] = vec3(s.device_position(), g);
  ROTAMAG_F(s, j, device_position_valid, true);
  ROTAMAG_F(s, j, enable, false);
  ROTAMAG_F(s, j, source_frame_stamp_ns, g.i64());
  return j;
}
inline json fill(msg::MagnetTask& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  ROTAMAG_E(s, j, placement, PLACEMENT_FIXED_AXIS);
  j["field_axis"] = vec3(s.field_axis(), g);
  j["direction"] = vec3(s.direction(), g);
  j["path"] = json::array();
  for (int i = 0; i < 3; ++i) {
    msg::Vector3 v;
    j["path"].push_back(vec3(v, g));
    s.path().push_back(v);
  }
  j["offset"] = vec3(s.offset(), g);
  j["trajectory"] = json::array();
  for (int i = 0; i < 2; ++i) {
    msg::MagnetWaypoint w;
    json wj;
    wj["position"] = vec3(w.position(), g);
    ROTAMAG_F(w, wj, speed, g.d());
    s.trajectory().push_back(w);
    j["trajectory"].push_back(wj);
  }
  j["actuator_axis"] = vec3(s.actuator_axis(), g);
  ROTAMAG_F(s, j, distance, g.d());
  ROTAMAG_F(s, j, spin_rate, g.d());
  ROTAMAG_E(s, j, profile, SPIN_PROFILE_LATERAL_SEARCH);
  ROTAMAG_F(s, j, allow_step_out, true);
  ROTAMAG_F(s, j, duration, g.d());
  ROTAMAG_F(s, j, enable, true);
  ROTAMAG_F(s, j, command_id, g.u64());  // 8-byte aligned right after a boolean
  return j;
}
inline json fill(msg::OperatorAck& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, command_id, g.u64());
  ROTAMAG_F(s, j, command, g.s(32));
  ROTAMAG_F(s, j, responder, g.s(48));
  ROTAMAG_E(s, j, role, RESPONDER_DRIVE);
  ROTAMAG_F(s, j, accepted, true);
  ROTAMAG_F(s, j, reason, g.s(256));  // 4-byte aligned right after a boolean
  return j;
}
inline json fill(msg::MagnetPlannerStatus& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_F(s, j, device_id, g.s(32));
  ROTAMAG_F(s, j, active, true);
  ROTAMAG_E(s, j, placement, PLACEMENT_TRAJECTORY);
  ROTAMAG_E(s, j, profile, SPIN_PROFILE_LATERAL_LAW);
  j["field_axis"] = vec3(s.field_axis(), g);
  ROTAMAG_F(s, j, field_axis_error, g.d());
  j["magnet_target"] = vec3(s.magnet_target(), g);
  ROTAMAG_F(s, j, spin_rate, g.d());
  ROTAMAG_F(s, j, sync_limit, g.d());
  ROTAMAG_F(s, j, spin_limited, true);
  ROTAMAG_F(s, j, candidates, g.i32());
  ROTAMAG_F(s, j, feasible, g.i32());
  ROTAMAG_F(s, j, step_outs, g.i32());
  ROTAMAG_F(s, j, measured_speed, g.d());
  ROTAMAG_F(s, j, expected_speed, g.d());
  ROTAMAG_F(s, j, note, g.s(128));
  return j;
}
inline json fill(msg::MagnetCommand& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  j["position"] = vec3(s.position(), g);
  j["orientation"] = quat(s.orientation(), g);
  ROTAMAG_F(s, j, spin_angle, g.d());
  ROTAMAG_F(s, j, spin_rate, g.d());
  ROTAMAG_F(s, j, enabled, true);
  ROTAMAG_F(s, j, schedule_period, g.d());
  j["safe_position"] = vec3(s.safe_position(), g);
  ROTAMAG_F(s, j, safe_speed, g.d());
  j["schedule"] = json::array();
  for (int i = 0; i < 3; ++i) {
    msg::MagnetSample m;
    json mj;
    mj["position"] = vec3(m.position(), g);
    mj["velocity"] = vec3(m.velocity(), g);
    mj["orientation"] = quat(m.orientation(), g);
    mj["orientation_rate"] = quat(m.orientation_rate(), g);
    ROTAMAG_F(m, mj, spin_angle, g.d());
    ROTAMAG_F(m, mj, spin_rate, g.d());
    s.schedule().push_back(m);
    j["schedule"].push_back(mj);
  }
  return j;
}
inline json fill(msg::MagnetState& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  j["position"] = vec3(s.position(), g);
  j["orientation"] = quat(s.orientation(), g);
  ROTAMAG_F(s, j, spin_angle, g.d());
  ROTAMAG_F(s, j, spin_rate, g.d());
  j["dipole_moment"] = vec3(s.dipole_moment(), g);
  ROTAMAG_F(s, j, fault_flags, g.u32());
  return j;
}
inline json fill(msg::MagnetDriveStatus& s, Gen& g) {
  json j;
  j["header"] = header(s.header(), g);
  ROTAMAG_E(s, j, mode, DRIVE_FAULT);
  j["position"] = vec3(s.position(), g);
  j["velocity"] = vec3(s.velocity(), g);
  j["target_position"] = vec3(s.target_position(), g);
  j["rotation_axis"] = vec3(s.rotation_axis(), g);
  j["target_rotation_axis"] = vec3(s.target_rotation_axis(), g);
  ROTAMAG_F(s, j, spin_angle, g.d());
  ROTAMAG_F(s, j, spin_rate, g.d());
  ROTAMAG_F(s, j, requested_spin_rate, g.d());
  ROTAMAG_E(s, j, speed_law, SPEED_LAW_LATERAL_FORCE);
  ROTAMAG_F(s, j, retracting, true);
  ROTAMAG_F(s, j, at_retract, false);
  ROTAMAG_F(s, j, accepted_setpoints, g.u64());
  ROTAMAG_F(s, j, rejected_setpoints, g.u64());
  ROTAMAG_F(s, j, watchdog_trips, g.u64());
  ROTAMAG_F(s, j, workspace_guards, g.u64());
  ROTAMAG_F(s, j, last_error, g.s(128));
  return j;
}

#undef ROTAMAG_F
#undef ROTAMAG_E

// Calls f.template operator()<PubSubType>(topic type name) for every top-level rotamag type: the visitor
// pattern keeps one list for both test binaries.
template <class F>
void forEachTopicType(F&& f) {
  f.template operator()<msg::CameraFramePubSubType>("CameraFrame");
  f.template operator()<msg::CameraCalibrationPubSubType>("CameraCalibration");
  f.template operator()<msg::SimTickPubSubType>("SimTick");
  f.template operator()<msg::SimAckPubSubType>("SimAck");
  f.template operator()<msg::RotatingFieldSetpointPubSubType>("RotatingFieldSetpoint");
  f.template operator()<msg::DriveControlPubSubType>("DriveControl");
  f.template operator()<msg::CoilCommandPubSubType>("CoilCommand");
  f.template operator()<msg::CoilStatePubSubType>("CoilState");
  f.template operator()<msg::DriveStatusPubSubType>("DriveStatus");
  f.template operator()<msg::VelocityCommandPubSubType>("VelocityCommand");
  f.template operator()<msg::PositionGoalPubSubType>("PositionGoal");
  f.template operator()<msg::PlannerStatusPubSubType>("PlannerStatus");
  f.template operator()<msg::DeviceStatePubSubType>("DeviceState");
  f.template operator()<msg::DevicePosePubSubType>("DevicePose");
  f.template operator()<msg::HealthPubSubType>("Health");
  f.template operator()<msg::MagnetSetpointPubSubType>("MagnetSetpoint");
  f.template operator()<msg::MagnetTaskPubSubType>("MagnetTask");
  f.template operator()<msg::MagnetPlannerStatusPubSubType>("MagnetPlannerStatus");
  f.template operator()<msg::MagnetCommandPubSubType>("MagnetCommand");
  f.template operator()<msg::MagnetStatePubSubType>("MagnetState");
  f.template operator()<msg::MagnetDriveStatusPubSubType>("MagnetDriveStatus");
  f.template operator()<msg::OperatorAckPubSubType>("OperatorAck");
}

}  // namespace rotamag::testing::samples
