#include "rotamag/bench/magnet_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rotamag/magnet/axis_map.h"

namespace rotamag::bench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTravelStep = 0.1;  // [s] path length sampled at this spacing (the 200 Hz samples add no length)

// The latest sample at or before t (nullptr before the first).
template <class S>
const S* latestAt(const std::vector<S>& v, double t) {
  auto it = std::upper_bound(v.begin(), v.end(), t, [](double x, const S& s) { return x < s.t; });
  if (it == v.begin()) return nullptr;
  return &*std::prev(it);
}

std::string num(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

}  // namespace

Vec3 fieldAxisAtDevice(const Vec3& magnet, const Vec3& spin_axis, double spin_rate, const Vec3& device) {
  const Vec3 p = device - magnet;
  if (p.norm() < 1e-9 || spin_axis.norm() < 1e-12 || spin_rate == 0 || !std::isfinite(spin_rate)) return Vec3::Zero();
  // A negative rate spins about -w_a: the field then turns about -w_h (eq 6 is linear in w_a).
  const Vec3 w_a = spin_rate > 0 ? Vec3(spin_axis) : Vec3(-spin_axis);
  return magnet::fieldAxisFromActuatorAxis(w_a, p);
}

double axisAngleDeg(const Vec3& a, const Vec3& b) {
  if (a.norm() < 1e-12 || b.norm() < 1e-12) return kNaN;
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

Vec3 pathTangentAt(const std::vector<Vec3>& path, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 tangent = Vec3::Zero();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    if (len2 <= 0) continue;
    const double s = std::clamp((p - path[i]).dot(d) / len2, 0.0, 1.0);
    const double dist = (p - (path[i] + s * d)).norm();
    if (dist < best) best = dist, tangent = d.normalized();
  }
  return tangent;
}

Vec3 rowMotionDirection(const MagnetSegment& seg, const Vec3& device_start, const Vec3& mean_velocity) {
  if (!seg.task.direction.isZero(0)) return seg.task.direction.normalized();
  if (seg.task.path.size() >= 2) {
    const Vec3 d = seg.task.path.back() - seg.task.path.front();
    if (d.norm() > 0) return d.normalized();
  }
  (void)device_start;
  return mean_velocity.norm() > 0 ? Vec3(mean_velocity.normalized()) : Vec3::Zero();
}

std::vector<MagnetRowMetrics> magnetRowMetrics(const MagnetScenario& sc, const MagnetRecording& rec,
                                               const std::vector<std::string>& skipped,
                                               const std::vector<Vec3>& device_starts) {
  std::vector<MagnetRowMetrics> out;
  for (std::size_t i = 0; i < sc.segments.size(); ++i) {
    const MagnetSegment& seg = sc.segments[i];
    const Vec3 start = i < device_starts.size() ? device_starts[i] : Vec3::Zero();
    std::vector<Vec3> path;
    for (const auto& q : seg.task.path) path.push_back(start + q);
    for (const auto& row : seg.rows) {
      MagnetRowMetrics m;
      m.name = row.name;
      m.segment = seg.name;
      m.figure = seg.figure;
      m.from = seg.start + row.from;
      m.to = seg.start + row.to;
      if (i < skipped.size() && !skipped[i].empty()) {
        m.skipped = skipped[i];
        out.push_back(m);
        continue;
      }
      std::vector<const DeviceTruthSample*> dev;
      for (const auto& s : rec.truth)
        if (s.device_id == seg.device_id && s.t >= m.from && s.t <= m.to) dev.push_back(&s);
      m.samples = dev.size();
      if (dev.size() < 2) {
        m.skipped = "no ground truth of " + seg.device_id + " in the window";
        out.push_back(m);
        continue;
      }
      const double span = dev.back()->t - dev.front()->t;
      m.device_start = dev.front()->position;
      m.device_end = dev.back()->position;
      m.mean_velocity = span > 0 ? Vec3((m.device_end - m.device_start) / span) : Vec3::Zero();
      const Vec3 direction = rowMotionDirection(seg, start, m.mean_velocity);
      Vec3 last = m.device_start;
      double last_t = dev.front()->t;
      double err_sum = 0, perp_sum = 0, force_along = 0, force_toward = 0, rate_sum = 0, cmd_sum = 0;
      int err_n = 0, perp_n = 0, force_n = 0, rate_n = 0, cmd_n = 0;
      double err_max = 0, perp_max = 0;
      Vec3 force_sum = Vec3::Zero();
      for (const DeviceTruthSample* s : dev) {
        if (s->t - last_t >= kTravelStep || s == dev.back()) {
          m.device_travel += (s->position - last).norm();
          last = s->position;
          last_t = s->t;
        }
        const MagnetStateSample* mag = latestAt(rec.magnet, s->t);
        const MagnetStatusSample* st = latestAt(rec.planner, s->t);
        Vec3 along = direction;
        if (path.size() >= 2) along = pathTangentAt(path, s->position);
        force_sum += s->force;
        force_along += s->force.dot(along);
        if (mag) {
          const Vec3 toward = mag->position - s->position;
          if (toward.norm() > 0) force_toward += s->force.dot(toward.normalized());
          const Vec3 w = fieldAxisAtDevice(mag->position, mag->spin_axis, mag->spin_rate, s->position);
          if (!w.isZero(0)) {
            if (st && st->active && !st->field_axis.isZero(0)) {
              const double e = axisAngleDeg(w, st->field_axis);
              err_sum += e, err_max = std::max(err_max, e), ++err_n;
            }
            if (path.size() >= 2 && st && st->active) {  // once the task ended the magnet retracts
              const double e = std::abs(90.0 - axisAngleDeg(w, pathTangentAt(path, s->position)));
              perp_sum += e, perp_max = std::max(perp_max, e), ++perp_n;
            }
          }
        }
        ++force_n;
      }
      for (const auto& s : rec.magnet)
        if (s.t >= m.from && s.t <= m.to) rate_sum += std::abs(s.spin_rate), ++rate_n;
      int step_outs = 0;
      for (const auto& s : rec.planner)
        if (s.t >= m.from && s.t <= m.to && s.active) cmd_sum += s.spin_rate, ++cmd_n, step_outs = s.step_outs;
      m.step_outs = step_outs;
      m.mean_speed = span > 0 ? m.device_travel / span : 0;
      if (err_n) m.axis_error_mean_deg = err_sum / err_n, m.axis_error_max_deg = err_max;
      if (perp_n) m.perpendicular_mean_deg = perp_sum / perp_n, m.perpendicular_max_deg = perp_max;
      m.spin_rate_mean = rate_n ? rate_sum / rate_n : 0;
      m.spin_rate_commanded = cmd_n ? cmd_sum / cmd_n : 0;
      m.force_mean = force_n ? Vec3(force_sum / force_n) : Vec3::Zero();
      m.force_along = force_n ? force_along / force_n : 0;
      m.force_toward = force_n ? force_toward / force_n : 0;
      bool first_magnet = true;
      Vec3 mlast = Vec3::Zero();
      double mlast_t = 0;
      for (const auto& s : rec.magnet) {
        if (s.t < m.from || s.t > m.to) continue;
        if (first_magnet) {
          m.magnet_start = mlast = s.position;
          m.magnet_min_z = m.magnet_max_z = s.position.z();
          mlast_t = s.t;
          first_magnet = false;
        }
        if (s.t - mlast_t >= kTravelStep) m.magnet_travel += (s.position - mlast).norm(), mlast = s.position, mlast_t = s.t;
        m.magnet_end = s.position;
        m.magnet_min_z = std::min(m.magnet_min_z, s.position.z());
        m.magnet_max_z = std::max(m.magnet_max_z, s.position.z());
      }
      m.magnet_travel += (m.magnet_end - mlast).norm();
      out.push_back(m);
    }
  }

  // Bounds (a second pass: a row may be compared with another).
  auto find = [&](const std::string& name) -> const MagnetRowMetrics* {
    for (const auto& m : out)
      if (m.name == name) return &m;
    return nullptr;
  };
  std::size_t k = 0;
  for (std::size_t i = 0; i < sc.segments.size(); ++i) {
    const MagnetSegment& seg = sc.segments[i];
    for (const auto& row : seg.rows) {
      MagnetRowMetrics& m = out[k++];
      const MagnetExpect& e = row.expect;
      if (!e.any() || !m.skipped.empty()) continue;
      std::string fail;
      auto add = [&](const std::string& f) { fail += (fail.empty() ? "" : "; ") + f; };
      if (e.axis_error_deg) {
        if (!m.axis_error_max_deg)
          add("no field-axis samples (magnet state or planner status missing)");
        else if (*m.axis_error_max_deg > *e.axis_error_deg)
          add("axis error " + num("%.2f", *m.axis_error_max_deg) + " deg > " + num("%.2f", *e.axis_error_deg));
      }
      if (e.perpendicular_deg) {
        if (!m.perpendicular_max_deg)
          add("no path or no field-axis samples");
        else if (*m.perpendicular_max_deg > *e.perpendicular_deg)
          add("off perpendicular " + num("%.2f", *m.perpendicular_max_deg) + " deg > " + num("%.2f", *e.perpendicular_deg));
      }
      if (e.min_speed && m.mean_speed < *e.min_speed)
        add("speed " + num("%.2f", m.mean_speed * 1e3) + " mm/s < " + num("%.2f", *e.min_speed * 1e3));
      if (e.end_within) {
        if (seg.task.path.empty()) {
          add("end_within needs a path");
        } else {
          const double d = (m.device_end - ((i < device_starts.size() ? device_starts[i] : Vec3::Zero()) + seg.task.path.back())).norm();
          if (d > *e.end_within) add("ended " + num("%.1f", d * 1e3) + " mm from the path's end > " + num("%.1f", *e.end_within * 1e3));
        }
      }
      if (!e.speed_vs.empty()) {
        const MagnetRowMetrics* ref = find(e.speed_vs);
        if (!ref || !ref->skipped.empty() || ref->mean_speed <= 0) {
          add("reference row '" + e.speed_vs + "' not measured");
        } else {
          const double rel = (m.mean_speed - ref->mean_speed) / ref->mean_speed;
          if (std::abs(rel) > e.speed_tolerance)
            add("speed " + num("%+.0f", rel * 100) + " % vs '" + e.speed_vs + "' (bound " + num("%.0f", e.speed_tolerance * 100) + " %)");
        }
      }
      if (!e.attraction_vs.empty()) {
        const MagnetRowMetrics* ref = find(e.attraction_vs);
        if (!ref || !ref->skipped.empty()) {
          add("reference row '" + e.attraction_vs + "' not measured");
        } else if (ref->force_toward <= 0) {
          add("reference row '" + e.attraction_vs + "' has no attraction to compare with");
        } else if (m.force_toward > e.attraction_ratio * ref->force_toward) {
          add("attraction " + num("%.2f", m.force_toward / ref->force_toward) + " x '" + e.attraction_vs + "' > " +
              num("%.2f", e.attraction_ratio));
        }
      }
      m.pass = fail.empty();
      m.failure = fail;
    }
  }
  return out;
}

bool allMagnetRowsPassed(const std::vector<MagnetRowMetrics>& rows) {
  for (const auto& m : rows)
    if (m.pass && !*m.pass) return false;
  return true;
}

}  // namespace rotamag::bench
