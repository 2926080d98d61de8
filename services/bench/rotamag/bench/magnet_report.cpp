#include "rotamag/bench/magnet_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace rotamag::bench {

namespace {

std::string f(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), fmt, v);
  return b;
}

std::string mm(const Vec3& p) { return "(" + f("%.1f", p.x() * 1e3) + ", " + f("%.1f", p.y() * 1e3) + ", " + f("%.1f", p.z() * 1e3) + ")"; }

std::string pair(const std::optional<double>& a, const std::optional<double>& b, const char* fmt) {
  if (!a || !b) return "—";
  return f(fmt, *a) + " / " + f(fmt, *b);
}

// A cell's text: '|' (e.g. in "|p| = 150 mm") would end the Markdown cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string formatMagnetTable(const std::vector<MagnetRowMetrics>& rows) {
  std::ostringstream s;
  s << "| row | figure | window [s] | device start → end [mm] | speed [mm/s] | magnet start → end [mm] (z range) | "
       "axis error mean / max [°] | ⟂ path mean / max [°] | spin cmd / actual [rad/s] | F along / toward magnet [mN] | check |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : rows) {
    s << "| " << cell(m.name) << " | " << (m.figure.empty() ? "—" : cell(m.figure)) << " | ";
    if (!m.skipped.empty()) {
      s << "— | skipped: " << cell(m.skipped) << " | | | | | | | skipped |\n";
      continue;
    }
    s << f("%.1f", m.from) << "–" << f("%.1f", m.to) << " | " << mm(m.device_start) << " → " << mm(m.device_end) << " | "
      << f("%.2f", m.mean_speed * 1e3) << " | " << mm(m.magnet_start) << " → " << mm(m.magnet_end) << " ("
      << f("%.0f", m.magnet_min_z * 1e3) << "–" << f("%.0f", m.magnet_max_z * 1e3) << ") | "
      << pair(m.axis_error_mean_deg, m.axis_error_max_deg, "%.3f") << " | "
      << pair(m.perpendicular_mean_deg, m.perpendicular_max_deg, "%.2f") << " | " << f("%.2f", m.spin_rate_commanded)
      << " / " << f("%.2f", m.spin_rate_mean) << (m.step_outs ? " (" + std::to_string(m.step_outs) + " step-outs)" : "")
      << " | " << f("%+.3f", m.force_along * 1e3) << " / " << f("%+.3f", m.force_toward * 1e3) << " | "
      << (!m.pass ? "—" : *m.pass ? "pass" : "FAIL: " + cell(m.failure)) << " |\n";
  }
  return s.str();
}

std::string formatMagnetSummaryMarkdown(const MagnetScenario& sc, const MagnetRunInfo& info,
                                        const std::vector<MagnetRowMetrics>& rows) {
  std::ostringstream s;
  s << "# " << sc.name << "\n\n";
  if (!sc.description.empty()) s << sc.description << "\n\n";
  s << "- scenario: `" << info.scenario_file << "`; plant: `" << info.plant_config << "`\n";
  s << "- device poses: " << info.poses << "\n";
  s << "- outcome: " << info.outcome << "; all bounds held: " << (allMagnetRowsPassed(rows) ? "yes" : "NO") << "\n\n";
  s << formatMagnetTable(rows) << "\n";
  s << "Axis error: the field's rotation axis at the device (ch.4 eq 6 of the magnet's measured spin axis at the "
       "measured p = device − magnet) against the planner's commanded w_h. ⟂ path: |90° − angle(that axis, the path's "
       "tangent)|. Forces: mean magnetic force on the device along its motion and toward the magnet.\n\n";
  s << "samples:";
  for (const auto& [k, v] : info.counts) s << " " << k << " " << v << ";";
  s << "\n";
  if (!info.picture.empty()) s << "\npicture: `" << info.picture << "`\n";
  return s.str();
}

nlohmann::json magnetSummaryJson(const MagnetScenario& sc, const MagnetRunInfo& info,
                                 const std::vector<MagnetRowMetrics>& rows) {
  nlohmann::json j;
  j["name"] = sc.name;
  j["scenario"] = info.scenario_file;
  j["plant"] = info.plant_config;
  j["poses"] = info.poses;
  j["outcome"] = info.outcome;
  j["all_passed"] = allMagnetRowsPassed(rows);
  j["counts"] = info.counts;
  j["picture"] = info.picture;
  j["rows"] = nlohmann::json::array();
  for (const auto& m : rows) {
    nlohmann::json r;
    r["name"] = m.name;
    r["segment"] = m.segment;
    r["figure"] = m.figure;
    r["skipped"] = m.skipped.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.skipped);
    r["from"] = m.from;
    r["to"] = m.to;
    r["samples"] = m.samples;
    r["device_start"] = vec(m.device_start);
    r["device_end"] = vec(m.device_end);
    r["device_travel"] = m.device_travel;
    r["mean_speed"] = m.mean_speed;
    r["mean_velocity"] = vec(m.mean_velocity);
    r["magnet_start"] = vec(m.magnet_start);
    r["magnet_end"] = vec(m.magnet_end);
    r["magnet_travel"] = m.magnet_travel;
    r["magnet_z_range"] = {m.magnet_min_z, m.magnet_max_z};
    r["axis_error_mean_deg"] = opt(m.axis_error_mean_deg);
    r["axis_error_max_deg"] = opt(m.axis_error_max_deg);
    r["perpendicular_mean_deg"] = opt(m.perpendicular_mean_deg);
    r["perpendicular_max_deg"] = opt(m.perpendicular_max_deg);
    r["spin_rate_mean"] = m.spin_rate_mean;
    r["spin_rate_commanded"] = m.spin_rate_commanded;
    r["force_along"] = m.force_along;
    r["force_toward"] = m.force_toward;
    r["force_mean"] = vec(m.force_mean);
    r["step_outs"] = m.step_outs;
    r["pass"] = m.pass ? nlohmann::json(*m.pass) : nlohmann::json(nullptr);
    r["failure"] = m.failure;
    j["rows"].push_back(r);
  }
  return j;
}

}  // namespace rotamag::bench
