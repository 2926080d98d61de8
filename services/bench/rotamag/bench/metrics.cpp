#include "rotamag/bench/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace rotamag::bench {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / kPi;

// First sample with t >= t0.
std::vector<GroundTruthSample>::const_iterator lowerBound(const std::vector<GroundTruthSample>& s, double t0) {
  return std::lower_bound(s.begin(), s.end(), t0, [](const GroundTruthSample& a, double t) { return a.t < t; });
}
}  // namespace

std::optional<Vec3> leastSquaresSlope(const std::vector<GroundTruthSample>& samples, double t0, double t1, int* count) {
  // Two passes about the means: well conditioned with epoch-sized t offsets removed already, and exact for a line.
  int n = 0;
  double t_mean = 0;
  Vec3 p_mean = Vec3::Zero();
  const auto first = lowerBound(samples, t0);
  for (auto it = first; it != samples.end() && it->t <= t1; ++it) {
    ++n;
    t_mean += it->t;
    p_mean += it->position;
  }
  if (count) *count = n;
  if (n < 3) return std::nullopt;
  t_mean /= n;
  p_mean /= n;
  double stt = 0;
  Vec3 stp = Vec3::Zero();
  for (auto it = first; it != samples.end() && it->t <= t1; ++it) {
    const double dt = it->t - t_mean;
    stt += dt * dt;
    stp += dt * (it->position - p_mean);
  }
  if (stt <= 0) return std::nullopt;
  return Vec3(stp / stt);
}

Vec3 positionAt(const std::vector<GroundTruthSample>& s, double t) {
  if (t <= s.front().t) return s.front().position;
  if (t >= s.back().t) return s.back().position;
  const auto hi = lowerBound(s, t);
  const auto lo = hi - 1;
  const double f = (t - lo->t) / (hi->t - lo->t);
  return lo->position + f * (hi->position - lo->position);
}

double chunkedSpeed(const std::vector<GroundTruthSample>& s, double t0, double t1, double chunk) {
  if (s.empty() || !(t1 > t0) || !(chunk > 0)) return kNaN;
  const int n = std::max(1, static_cast<int>(std::lround((t1 - t0) / chunk)));
  const double h = (t1 - t0) / n;
  double sum = 0;
  int used = 0;
  for (int k = 0; k < n; ++k) {
    if (auto v = leastSquaresSlope(s, t0 + k * h, t0 + (k + 1) * h)) {
      sum += v->norm();
      ++used;
    }
  }
  return used > 0 ? sum / used : kNaN;
}

double angleBetweenDeg(const Vec3& a, const Vec3& b) {
  if (a.norm() == 0 || b.norm() == 0 || !a.allFinite() || !b.allFinite()) return kNaN;
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg;
}

double elevationDeg(const Vec3& v) {
  if (v.norm() == 0 || !v.allFinite()) return kNaN;
  return std::atan2(v.z(), std::hypot(v.x(), v.y())) * kRadToDeg;
}

double distanceToPolyline(const Vec3& p, const std::vector<Vec3>& points) {
  if (points.empty()) return kNaN;
  double best = (p - points.front()).norm();
  for (size_t k = 1; k < points.size(); ++k) {
    const Vec3 a = points[k - 1], ab = points[k] - a;
    const double len2 = ab.squaredNorm();
    const double f = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + f * ab)).norm());
  }
  return best;
}

Vec3 polylineTangentNear(const Vec3& p, const std::vector<Vec3>& points) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 tangent = Vec3::Zero();
  for (size_t k = 1; k < points.size(); ++k) {
    const Vec3 a = points[k - 1], ab = points[k] - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= 0) continue;
    const double f = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    const double d = (p - (a + f * ab)).norm();
    if (d < best) best = d, tangent = ab.normalized();
  }
  return tangent;
}

double maxDistanceToPolyline(const std::vector<GroundTruthSample>& samples, double t0, double t1,
                             const std::vector<Vec3>& points) {
  double worst = kNaN;
  for (auto it = lowerBound(samples, t0); it != samples.end() && it->t <= t1; ++it) {
    const double d = distanceToPolyline(it->position, points);
    if (!(worst >= d)) worst = d;
  }
  return worst;
}

LocalizationError localizationError(const std::vector<PoseSample>& poses, const std::vector<GroundTruthSample>& gt) {
  LocalizationError e;
  e.poses = static_cast<int>(poses.size());
  if (gt.empty()) return e;
  double sum2 = 0, worst = 0;
  Vec3 sum = Vec3::Zero();
  for (const auto& p : poses) {
    // The pose describes the instant its frame was exposed, not when it was published.
    if (p.frame_t < gt.front().t || p.frame_t > gt.back().t || !p.position.allFinite()) continue;
    const Vec3 d = p.position - positionAt(gt, p.frame_t);
    ++e.matched;
    sum += d;
    sum2 += d.squaredNorm();
    worst = std::max(worst, d.norm());
  }
  if (e.matched == 0) return e;
  e.rms_um = std::sqrt(sum2 / e.matched) * 1e6;
  e.max_um = worst * 1e6;
  e.bias_um = sum / e.matched * 1e6;
  return e;
}

namespace {

// Mean angle between each chunk's least-squares slope and the commanded direction at the chunk (`direction`
// gives a unit vector, or zero where undefined, for the chunk's mid time and mean position).
template <typename Direction>
double chunkedDirectionError(const std::vector<GroundTruthSample>& s, double t0, double t1, double chunk, Direction direction) {
  if (s.empty() || !(t1 > t0) || !(chunk > 0)) return kNaN;
  const int n = std::max(1, static_cast<int>(std::lround((t1 - t0) / chunk)));
  const double h = (t1 - t0) / n;
  double sum = 0;
  int used = 0;
  for (int k = 0; k < n; ++k) {
    const double a = t0 + k * h, b = a + h;
    const auto v = leastSquaresSlope(s, a, b);
    if (!v) continue;
    const Vec3 d = direction(0.5 * (a + b), 0.5 * (positionAt(s, a) + positionAt(s, b)));
    const double err = angleBetweenDeg(d, *v);
    if (std::isfinite(err)) sum += err, ++used;
  }
  return used > 0 ? sum / used : kNaN;
}

void openLoopMetrics(const Scenario& sc, const Segment& seg, const std::vector<GroundTruthSample>& gt, SegmentMetrics& m) {
  m.commanded = seg.velocity;
  m.commanded_speed = seg.velocity.norm();
  m.commanded_elevation_deg = elevationDeg(seg.velocity);
  if (seg.turn) {
    m.kind = "turn";
    m.window_start = seg.start + seg.ramp;
    m.window_end = m.window_start + seg.turn->duration;
  } else {
    m.kind = seg.velocity.norm() == 0 ? "hover" : "steady";
    m.window_start = std::max(seg.steadyFrom(), seg.end() - 0.6 * seg.duration);
    m.window_end = seg.end();
  }

  // Commanded vertical travel over the whole segment (midpoint rule: exact on linear ramps, and never
  // samples a boundary, where the next segment's command starts).
  const int steps = 2000;
  const double h = seg.duration / steps;
  double dz = 0;
  for (int k = 0; k < steps; ++k) dz += h * sc.velocityAt(seg.start + (k + 0.5) * h).z();
  m.commanded_dz_um = dz * 1e6;

  if (m.window_end > m.window_start) {
    if (seg.turn) {
      int n = 0;
      leastSquaresSlope(gt, m.window_start, m.window_end, &n);
      m.samples = n;
      // Chunks of a tenth of the turn (at least 1 s, which spans more than one wobble at hover-like Omega).
      const double chunk = std::max(1.0, 0.1 * (m.window_end - m.window_start));
      if (n >= 3) {
        m.achieved_speed = chunkedSpeed(gt, m.window_start, m.window_end, chunk);
        m.direction_error_deg = chunkedDirectionError(gt, m.window_start, m.window_end, chunk, [&](double t, const Vec3&) {
          const Vec3 v = sc.velocityAt(t);
          return v.norm() > 0 ? Vec3(v.normalized()) : Vec3::Zero();
        });
      }
    } else if (auto slope = leastSquaresSlope(gt, m.window_start, m.window_end, &m.samples)) {
      m.achieved = *slope;
      m.achieved_speed = slope->norm();
      // A hover's residual drift has no meaningful direction to compare with.
      if (m.kind != "hover") m.achieved_elevation_deg = elevationDeg(*slope);
      m.direction_error_deg = angleBetweenDeg(seg.velocity, *slope);
    }
  }
  m.reported = seg.report && m.samples >= 3 && std::isfinite(m.achieved_speed);
}

void closedLoopMetrics(const Segment& seg, int index, const std::vector<GroundTruthSample>& gt,
                       const std::vector<GoalSample>& goals, SegmentMetrics& m) {
  m.mode = "closed";
  m.kind = seg.hold ? "hold" : "path";
  m.commanded_speed = seg.pathSpeed();
  m.commanded = seg.straightPath() ? Vec3(seg.pathDirection() * seg.pathSpeed()) : Vec3::Zero();
  if (seg.straightPath()) m.commanded_elevation_deg = elevationDeg(m.commanded);
  if (seg.hold) {
    m.window_start = seg.start + 0.4 * seg.duration;  // like a hover: its last 60 %
  } else {
    // The cruise: the reference accelerates at the start and brakes at the end of the expected travel.
    m.window_start = seg.start + 0.15 * seg.expected_duration;
  }
  m.window_end = seg.hold ? seg.end() : seg.start + 0.85 * seg.expected_duration;
  if (!seg.hold && !seg.path.empty()) m.commanded_dz_um = seg.path.back().offset.z() * 1e6;

  // The goal the runner sent for this segment (the last one if it had to resend it).
  const GoalSample* goal = nullptr;
  for (const auto& g : goals) {
    if (g.segment == index) goal = &g;
  }
  m.reported = seg.report;
  if (!goal) {
    m.skipped = true;
    return;
  }
  const std::vector<Vec3> commanded_path = goal->polyline();
  // From the goal on (the runner may have waited for a fresh pose before sending it). A hold is judged once
  // settled, over the same window as its achieved velocity (the last 60 %): the device comes to it from a
  // re-centre or a path and still carries that motion for the first seconds; "holds within +-50 um" is the
  // steady state (the integration test ClosedLoop.Viscosity* judges it the same way, after settling).
  const double from = seg.hold ? std::max({seg.start, goal->t, m.window_start}) : std::max(seg.start, goal->t);
  const double worst = maxDistanceToPolyline(gt, from, seg.end(), seg.hold ? std::vector<Vec3>{goal->waypoints.back()} : commanded_path);
  (seg.hold ? m.max_hold_error_um : m.max_cross_track_um) = worst * 1e6;

  if (!(m.window_end > m.window_start)) return;
  if (seg.hold || seg.straightPath()) {
    if (auto slope = leastSquaresSlope(gt, m.window_start, m.window_end, &m.samples)) {
      m.achieved = *slope;
      m.achieved_speed = slope->norm();
      if (!seg.hold) {
        m.achieved_elevation_deg = elevationDeg(*slope);
        m.direction_error_deg = angleBetweenDeg(m.commanded, *slope);
      }
    }
  } else {
    leastSquaresSlope(gt, m.window_start, m.window_end, &m.samples);
    const double chunk = std::max(1.0, 0.1 * (m.window_end - m.window_start));
    if (m.samples >= 3) {
      m.achieved_speed = chunkedSpeed(gt, m.window_start, m.window_end, chunk);
      // Against the tangent of the commanded path where the device is.
      m.direction_error_deg = chunkedDirectionError(gt, m.window_start, m.window_end, chunk, [&](double, const Vec3& p) {
        return polylineTangentNear(p, commanded_path);
      });
    }
  }
}

}  // namespace

std::vector<SegmentMetrics> segmentMetrics(const Scenario& sc, const std::vector<GroundTruthSample>& gt) {
  Recording rec;
  rec.ground_truth = gt;
  return segmentMetrics(sc, rec);
}

std::vector<SegmentMetrics> segmentMetrics(const Scenario& sc, const Recording& rec) {
  const auto& gt = rec.ground_truth;
  std::vector<SegmentMetrics> out;
  for (size_t i = 0; i < sc.segments.size(); ++i) {
    const Segment& seg = sc.segments[i];
    SegmentMetrics m;
    m.name = seg.name;
    m.group = seg.group();
    m.t_start = seg.start;
    m.t_end = seg.end();
    if (seg.closed) {
      closedLoopMetrics(seg, static_cast<int>(i), gt, rec.goals, m);
    } else {
      openLoopMetrics(sc, seg, gt, m);
    }
    if (!m.skipped && !gt.empty() && gt.front().t <= seg.start + 0.1 * seg.duration && gt.back().t >= seg.end() - 0.1 * seg.duration) {
      m.measured_dz_um = (positionAt(gt, seg.end()).z() - positionAt(gt, seg.start).z()) * 1e6;
      m.altitude_drift_um = m.measured_dz_um - m.commanded_dz_um;
    }

    // Expectations: every bound set must hold; missing data fails. A skipped closed-loop segment (no pose,
    // so no goal was sent) is not checked: the run reports the skip instead.
    const SegmentExpectation& e = seg.expect;
    if (!m.skipped && (e.speed_error || e.direction_error_deg || e.altitude_drift_um || e.cross_track_um || e.hold_error_um)) {
      std::ostringstream why;
      bool ok = true;
      if (e.speed_error) {
        const double err = m.commanded_speed > 0 ? std::abs(m.achieved_speed - m.commanded_speed) / m.commanded_speed : kNaN;
        if (!(err <= *e.speed_error)) {
          ok = false;
          why << "speed error " << err * 100 << " % > " << *e.speed_error * 100 << " %; ";
        }
      }
      if (e.direction_error_deg && !(m.direction_error_deg <= *e.direction_error_deg)) {
        ok = false;
        why << "direction error " << m.direction_error_deg << " deg > " << *e.direction_error_deg << " deg; ";
      }
      if (e.altitude_drift_um && !(std::abs(m.altitude_drift_um) <= *e.altitude_drift_um)) {
        ok = false;
        why << "altitude drift " << m.altitude_drift_um << " um > " << *e.altitude_drift_um << " um; ";
      }
      if (e.cross_track_um && !(m.max_cross_track_um <= *e.cross_track_um)) {
        ok = false;
        why << "cross-track " << m.max_cross_track_um << " um > " << *e.cross_track_um << " um; ";
      }
      if (e.hold_error_um && !(m.max_hold_error_um <= *e.hold_error_um)) {
        ok = false;
        why << "hold error " << m.max_hold_error_um << " um > " << *e.hold_error_um << " um; ";
      }
      m.pass = ok;
      m.failure = why.str();
      if (!m.failure.empty()) m.failure.resize(m.failure.size() - 2);
    }
    out.push_back(m);
  }
  return out;
}

std::vector<size_t> tableOrder(const std::vector<SegmentMetrics>& metrics) {
  std::vector<std::string> groups;
  for (const auto& m : metrics) {
    if (m.reported && std::find(groups.begin(), groups.end(), m.group) == groups.end()) groups.push_back(m.group);
  }
  std::vector<size_t> order;
  for (const auto& g : groups) {
    for (const char* mode : {"open", "closed"}) {
      for (size_t i = 0; i < metrics.size(); ++i) {
        if (metrics[i].reported && metrics[i].group == g && metrics[i].mode == mode) order.push_back(i);
      }
    }
  }
  return order;
}

}  // namespace rotamag::bench
