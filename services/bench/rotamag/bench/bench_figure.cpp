#include "rotamag/bench/bench_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rotamag/bench/plot.h"

namespace rotamag::bench {

namespace {

using plot::Axes;
using plot::Series;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kBoundary(150, 150, 150);
// Components: x red, y green, z blue (BGR); commanded dark and thin, measured light and thick.
const cv::Scalar kCmd[3] = {cv::Scalar(20, 20, 190), cv::Scalar(20, 130, 20), cv::Scalar(190, 60, 20)};
const cv::Scalar kAch[3] = {cv::Scalar(130, 130, 255), cv::Scalar(120, 215, 120), cv::Scalar(255, 180, 120)};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

void segmentLines(Axes& ax, const Scenario& sc) {
  for (size_t i = 0; i < sc.segments.size(); ++i) ax.vline(sc.segments[i].start, kBoundary, std::to_string(i + 1));
}

void noData(cv::Mat& img, const Axes& ax, const std::string& what) {
  const cv::Rect b = ax.box();
  cv::putText(img, "no " + what + " received", cv::Point(b.x + b.width / 2 - 120, b.y + b.height / 2), cv::FONT_HERSHEY_SIMPLEX,
              0.7, cv::Scalar(0, 0, 200), 2, cv::LINE_AA);
}

// Open loop blue, closed loop orange (BGR); commanded paths dashed in the darker shade.
const cv::Scalar kOpen(170, 90, 20), kOpenCmd(100, 40, 0);
const cv::Scalar kClosed(20, 130, 240), kClosedCmd(0, 70, 150);
const cv::Scalar kPose(90, 170, 90);

// The dead-reckoned open-loop path: the ground-truth start plus the integral of the velocity commands (each
// held until the next), where the operator expects the device; NaN breaks it across closed-loop segments, and
// it restarts from the ground truth at the first command after one (the closed loop moved the device).
std::vector<Vec3> commandedOpenLoopPath(const Scenario& sc, const Recording& rec) {
  std::vector<Vec3> out;
  const auto& gt = rec.ground_truth;
  if (gt.empty() || rec.commands.empty() || sc.segments.empty()) return out;
  const int last = static_cast<int>(sc.segments.size()) - 1;
  auto closed = [&](int seg) { return sc.segments[static_cast<size_t>(std::clamp(seg, 0, last))].closed; };
  // Between two commands: was any closed-loop segment in between (or are they in one)?
  auto crossesClosed = [&](int a, int b) {
    for (int k = std::clamp(std::min(a, b), 0, last); k <= std::clamp(std::max(a, b), 0, last); ++k) {
      if (sc.segments[static_cast<size_t>(k)].closed) return true;
    }
    return false;
  };
  Vec3 p = positionAt(gt, rec.commands.front().t);
  bool broken = closed(rec.commands.front().segment);
  if (!broken) out.push_back(p);
  for (size_t i = 1; i < rec.commands.size(); ++i) {
    const auto& a = rec.commands[i - 1];
    const auto& b = rec.commands[i];
    if (crossesClosed(a.segment, b.segment)) {
      if (!broken && !out.empty()) out.push_back(Vec3::Constant(kNaN));
      broken = true;
      if (closed(b.segment)) continue;  // hovering through a skipped closed segment: not dead reckoning
      p = positionAt(gt, b.t);
      out.push_back(p);
      broken = false;
      continue;
    }
    p += a.velocity * (b.t - a.t);
    out.push_back(p);
  }
  return out;
}

void trajectoryPanel(cv::Mat& img, cv::Rect area, const std::string& title, const std::string& ylabel, int vertical,
                     const Scenario& sc, const Recording& rec) {
  Axes ax(img, area, title, "x [mm]", ylabel);
  const auto& gt = rec.ground_truth;
  const Vec3 origin = gt.empty() ? Vec3::Zero() : gt.front().position;
  auto add = [&](Series& s, const Vec3& p) {
    const Vec3 q = (p - origin) * 1e3;
    s.x.push_back(q.x());
    s.y.push_back(q[vertical]);
  };
  auto brk = [](Series& s) {
    s.x.push_back(kNaN);
    s.y.push_back(kNaN);
  };
  Series open, closed, open_cmd, closed_cmd, poses;
  open.colour = kOpen, open.thickness = 2, open.label = "open loop: helix centre O_h (ground truth)";
  closed.colour = kClosed, closed.thickness = 2, closed.label = "closed loop: O_h (ground truth)";
  open_cmd.colour = kOpenCmd, open_cmd.thickness = 1, open_cmd.dashed = true, open_cmd.label = "open loop: integrated velocity command";
  closed_cmd.colour = kClosedCmd, closed_cmd.thickness = 1, closed_cmd.dashed = true, closed_cmd.label = "closed loop: commanded path";
  poses.colour = kPose, poses.thickness = 0, poses.markers = true, poses.label = "localized poses (every 5th)";
  // Closed loop = a segment for which a goal was sent (a skipped one was hovered in open loop).
  std::vector<bool> flown_closed(sc.segments.size(), false);
  for (const auto& g : rec.goals) {
    if (g.segment >= 0 && static_cast<size_t>(g.segment) < flown_closed.size()) flown_closed[static_cast<size_t>(g.segment)] = true;
  }
  bool prev_closed = false;
  for (size_t i = 0; i < gt.size(); ++i) {
    const bool c = !sc.segments.empty() && flown_closed[static_cast<size_t>(sc.segmentAt(gt[i].t))];
    if (i > 0 && c != prev_closed) {
      // Join the two colours at the switch, then break the other one.
      add(c ? closed : open, gt[i - 1].position);
      brk(c ? open : closed);
    }
    add(c ? closed : open, gt[i].position);
    prev_closed = c;
  }
  for (const auto& p : commandedOpenLoopPath(sc, rec)) p.allFinite() ? add(open_cmd, p) : brk(open_cmd);
  for (const auto& g : rec.goals) {
    for (const auto& p : g.polyline()) add(closed_cmd, p);
    brk(closed_cmd);
  }
  for (size_t i = 0; i < rec.poses.size(); i += 5) add(poses, rec.poses[i].position);

  Series bounds;
  bounds.markers = true;
  bounds.colour = kInk;
  bounds.thickness = 2;
  bounds.label = "segment starts";
  std::vector<std::pair<cv::Point2d, int>> labels;
  for (size_t i = 0; !gt.empty() && i < sc.segments.size(); ++i) {
    const double t = sc.segments[i].start;
    if (t < gt.front().t || t > gt.back().t) continue;
    add(bounds, positionAt(gt, t));
    labels.push_back({cv::Point2d(bounds.x.back(), bounds.y.back()), static_cast<int>(i + 1)});
  }
  ax.autoLimits({open, closed, closed_cmd}, true, 0.08);
  ax.drawFrame();
  if (gt.empty()) {
    noData(img, ax, "ground truth");
    return;
  }
  ax.plot(poses);
  ax.plot(open_cmd);
  ax.plot(closed_cmd);
  ax.plot(open);
  ax.plot(closed);
  ax.plot(bounds);
  // Numbers next to the boundary dots; skip one that would overprint the previous label.
  cv::Point last(-1000, -1000);
  for (const auto& [p, n] : labels) {
    const cv::Point px = ax.toPixel(p.x, p.y);
    if (cv::norm(px - last) < 14) continue;
    ax.text(p.x, p.y, std::to_string(n), kInk, 0.42);
    last = px;
  }
  Series start;
  start.markers = true;
  start.thickness = 5;
  start.colour = cv::Scalar(40, 170, 40);
  start.label = "start";
  add(start, gt.front().position);
  Series end = start;
  end.colour = cv::Scalar(40, 40, 210);
  end.label = "end";
  end.x.clear(), end.y.clear();
  add(end, gt.back().position);
  ax.plot(start);
  ax.plot(end);
  std::vector<Series> legend = {open, open_cmd};
  if (!rec.goals.empty()) legend.push_back(closed), legend.push_back(closed_cmd);
  if (!rec.poses.empty()) legend.push_back(poses);
  legend.push_back(bounds), legend.push_back(start), legend.push_back(end);
  ax.legend(legend);
}

}  // namespace

std::vector<std::pair<double, Vec3>> smoothedVelocity(const std::vector<GroundTruthSample>& gt, double window, double step) {
  std::vector<std::pair<double, Vec3>> out;
  if (gt.size() < 3 || window <= 0 || step <= 0) return out;
  for (double t = gt.front().t + 0.5 * window; t <= gt.back().t - 0.5 * window; t += step) {
    if (auto v = leastSquaresSlope(gt, t - 0.5 * window, t + 0.5 * window)) out.push_back({t, *v});
  }
  return out;
}

double pitchFromVerticalDeg(const Vec3& axis, double up_sign) {
  const double n = axis.norm();
  if (!(n > 0)) return kNaN;
  return std::acos(std::clamp(up_sign * axis.z() / n, -1.0, 1.0)) * 180.0 / kPi;
}

double upSign(const std::vector<Vec3>& axes) {
  double z = 0;
  for (size_t i = 0; i < axes.size() && i < 50; ++i) z += axes[i].z();
  return z < 0 ? -1.0 : 1.0;
}

cv::Mat renderBenchFigure(const Scenario& sc, const Recording& rec, const std::vector<SegmentMetrics>& metrics) {
  const int W = 1600;
  // Segment list under the panels: two columns (names of closed-loop segments are long).
  const int legend_rows = static_cast<int>((sc.segments.size() + 1) / 2);
  const int H = 70 + 540 + 330 + 290 + 290 + 290 + 20 + 24 * legend_rows + 20;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));

  // Title.
  const std::string title = "rotamag bench: " + (sc.name.empty() ? std::string("scenario") : sc.name) + "   (device " +
                            sc.device_id + ", " + fmt("%.0f", sc.duration()) + " s)";
  cv::putText(img, title, cv::Point(20, 34), cv::FONT_HERSHEY_SIMPLEX, 0.85, kInk, 2, cv::LINE_AA);
  cv::putText(img, sc.description.empty() ? "simulated helical swimmer, velocity control with gravity compensation (seed ch.2)" : sc.description,
              cv::Point(20, 60), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);

  // (a) trajectories, equal scale: open loop and closed loop in two colours, commanded paths dashed.
  int y = 70;
  trajectoryPanel(img, cv::Rect(0, y, 980, 540), "(a) side view x-z (lateral camera)", "z [mm]", 2, sc, rec);
  trajectoryPanel(img, cv::Rect(980, y, 620, 540), "(a) top view x-y", "y [mm]", 1, sc, rec);
  y += 540;

  // The recorded span (a run whose closed loop was skipped ends early), else the scenario's.
  const double t_end = rec.ground_truth.empty() ? sc.duration() : rec.ground_truth.back().t;

  // (b) velocity components.
  {
    Axes ax(img, cv::Rect(0, y, W, 330), "(b) velocity: commanded (thin) and achieved (thick, 2 s sliding least-squares fit of the position)",
            "t [s]", "v [mm/s]");
    std::vector<Series> series;
    const char* names[3] = {"vx", "vy", "vz"};
    const auto vel = smoothedVelocity(rec.ground_truth, 2.0, 0.1);
    for (int c = 0; c < 3; ++c) {
      Series a;
      a.colour = kAch[c];
      a.thickness = 3;
      a.label = std::string(names[c]) + " achieved";
      for (const auto& [t, v] : vel) a.x.push_back(t), a.y.push_back(v[c] * 1e3);
      series.push_back(a);
    }
    for (int c = 0; c < 3; ++c) {
      Series s;
      s.colour = kCmd[c];
      s.thickness = 1;
      s.label = std::string(names[c]) + " commanded";
      // Drawn as steps: a command holds until the next one.
      for (size_t i = 0; i < rec.commands.size(); ++i) {
        if (i > 0) s.x.push_back(rec.commands[i].t), s.y.push_back(rec.commands[i - 1].velocity[c] * 1e3);
        s.x.push_back(rec.commands[i].t);
        s.y.push_back(rec.commands[i].velocity[c] * 1e3);
      }
      series.push_back(s);
    }
    ax.setXLimits(0, t_end);
    ax.autoLimitsY(series);
    ax.drawFrame();
    segmentLines(ax, sc);
    for (const auto& s : series) ax.plot(s);
    if (rec.ground_truth.empty()) noData(img, ax, "ground truth");
    ax.legend(series);
    y += 330;
  }

  // (c) pitch of x~ (planner) and of the helix axis x_h (plant).
  {
    Axes ax(img, cv::Rect(0, y, W, 290), "(c) pitch from vertical: field rotation axis x~ (planner) and helix axis x_h (plant)",
            "t [s]", "pitch [deg]");
    std::vector<Vec3> axes;
    for (const auto& p : rec.planner) axes.push_back(p.axis);
    const double up = upSign(axes);
    Series cmd;
    cmd.colour = cv::Scalar(20, 20, 190);
    cmd.thickness = 2;
    cmd.label = "x~ (planner, seed ch.2 eq 59)";
    for (const auto& p : rec.planner) cmd.x.push_back(p.t), cmd.y.push_back(pitchFromVerticalDeg(p.axis, up));
    std::vector<Vec3> helix;
    for (const auto& g : rec.ground_truth) helix.push_back(g.orientation * Vec3::UnitX());
    const double up_h = upSign(helix);
    Series act;
    act.colour = cv::Scalar(200, 150, 60);
    act.thickness = 1;
    act.label = "x_h (ground truth)";
    for (size_t i = 0; i < helix.size(); ++i) act.x.push_back(rec.ground_truth[i].t), act.y.push_back(pitchFromVerticalDeg(helix[i], up_h));
    ax.setXLimits(0, t_end);
    ax.autoLimitsY({cmd, act});
    ax.drawFrame();
    segmentLines(ax, sc);
    ax.plot(act);
    ax.plot(cmd);
    if (rec.planner.empty()) noData(img, ax, "planner status");
    ax.legend({cmd, act});
    y += 290;
  }

  // (d) Omega.
  {
    Axes ax(img, cv::Rect(0, y, W, 290), "(d) field rotation speed Omega", "t [s]", "Omega [rad/s]");
    Series planner;
    planner.colour = cv::Scalar(20, 20, 190);
    planner.thickness = 2;
    planner.label = "Omega (planner)";
    Series unlimited;
    unlimited.colour = cv::Scalar(160, 160, 160);
    unlimited.thickness = 1;
    unlimited.label = "Omega before the step-out guard";
    bool limited = false;
    for (const auto& p : rec.planner) {
      planner.x.push_back(p.t), planner.y.push_back(p.omega);
      unlimited.x.push_back(p.t), unlimited.y.push_back(p.omega_unlimited);
      limited = limited || std::abs(p.omega_unlimited - p.omega) > 1e-6;
    }
    Series drive;
    drive.colour = cv::Scalar(60, 160, 60);
    drive.thickness = 1;
    drive.label = "Omega synthesised (coil drive)";
    for (const auto& d : rec.drive) drive.x.push_back(d.t), drive.y.push_back(d.angular_velocity);
    std::vector<Series> all = {planner, drive};
    if (limited) all.push_back(unlimited);
    ax.setXLimits(0, t_end);
    ax.autoLimitsY(all);
    ax.drawFrame();
    segmentLines(ax, sc);
    for (auto it = all.rbegin(); it != all.rend(); ++it) ax.plot(*it);
    if (rec.planner.empty()) noData(img, ax, "planner status");
    ax.legend(all);
    y += 290;
  }

  // (e) closed loop: distance of the ground truth from the commanded path, and the localization error.
  {
    Axes ax(img, cv::Rect(0, y, W, 290),
            "(e) closed loop: distance of O_h (ground truth) from the commanded path or hold point, and localization error |pose - truth|",
            "t [s]", "distance [um]");
    Series track;
    track.colour = kClosed;
    track.thickness = 2;
    track.label = "distance from the commanded path (closed-loop segments)";
    for (const auto& g : rec.goals) {
      const Segment& seg = sc.segments[static_cast<size_t>(std::clamp(g.segment, 0, static_cast<int>(sc.segments.size()) - 1))];
      const std::vector<Vec3> path = seg.hold ? std::vector<Vec3>{g.waypoints.back()} : g.polyline();
      for (const auto& s : rec.ground_truth) {
        if (s.t < g.t || s.t > seg.end()) continue;
        track.x.push_back(s.t), track.y.push_back(distanceToPolyline(s.position, path) * 1e6);
      }
      track.x.push_back(kNaN), track.y.push_back(kNaN);
    }
    Series loc;
    loc.colour = kPose;
    loc.thickness = 1;
    loc.label = "localization error |pose - ground truth at the frame time|";
    for (const auto& p : rec.poses) {
      if (rec.ground_truth.empty() || p.frame_t < rec.ground_truth.front().t || p.frame_t > rec.ground_truth.back().t) continue;
      loc.x.push_back(p.frame_t), loc.y.push_back((p.position - positionAt(rec.ground_truth, p.frame_t)).norm() * 1e6);
    }
    ax.setXLimits(0, t_end);
    ax.autoLimitsY({track, loc});
    ax.drawFrame();
    segmentLines(ax, sc);
    ax.plot(loc);
    ax.plot(track);
    if (rec.poses.empty()) noData(img, ax, "localized pose (rotamag/device/pose)");
    ax.legend({track, loc});
    y += 290;
  }

  // Segment list, with the table's achieved speed where it has one; closed-loop segments in the closed-loop colour.
  y += 20;
  for (size_t i = 0; i < sc.segments.size(); ++i) {
    const Segment& s = sc.segments[i];
    std::string line = std::to_string(i + 1) + "  " + (s.closed ? "[closed] " : "") + s.name + "  (" + fmt("%.1f", s.start) +
                       "-" + fmt("%.1f", s.end()) + " s";
    if (i < metrics.size() && metrics[i].skipped) {
      line += ", skipped";
    } else if (i < metrics.size() && metrics[i].reported && std::isfinite(metrics[i].achieved_speed)) {
      line += ", " + fmt("%.3f", metrics[i].commanded_speed * 1e3) + " -> " + fmt("%.3f", metrics[i].achieved_speed * 1e3) + " mm/s";
    }
    line += ")";
    const int col = static_cast<int>(i) / legend_rows, row = static_cast<int>(i) % legend_rows;
    cv::putText(img, line, cv::Point(20 + col * 800, y + row * 24), cv::FONT_HERSHEY_SIMPLEX, 0.45, s.closed ? kClosedCmd : kInk, 1,
                cv::LINE_AA);
  }
  return img;
}

bool writeBenchFigure(const std::string& path, const Scenario& sc, const Recording& rec,
                      const std::vector<SegmentMetrics>& metrics) {
  const cv::Mat img = renderBenchFigure(sc, rec, metrics);
  try {
    return cv::imwrite(path, img);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace rotamag::bench
