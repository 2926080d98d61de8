#include "rotamag/vision/localization_config.h"

#include <cmath>
#include <string>

#include "rotamag/config/yaml_reader.h"

namespace rotamag::vision {

LocalizationConfig loadLocalizationConfig(const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root = loadYamlFile(path);
  r.onlyKeys(root, "", {"source", "cameras_file", "use_calibration_topic", "devices", "segmentation", "stereo",
                        "tracker", "pose_gates", "grouping", "video"});
  LocalizationConfig cfg;
  const std::string source = r.string(root, "", "source", "dds");
  if (source == "dds") cfg.source = FrameSource::kDds;
  else if (source == "video") cfg.source = FrameSource::kVideo;
  else r.fail(root["source"], "source", "must be 'dds' or 'video'");
  cfg.cameras_file = resolveRelative(path, r.string(root, "", "cameras_file", "cameras.yaml"));
  cfg.rig = camera::loadCameraRig(cfg.cameras_file);
  cfg.use_calibration_topic = r.boolean(root, "", "use_calibration_topic", true);

  const YAML::Node devs = r.require(root, "", "devices");
  if (!devs.IsSequence() || devs.size() == 0) r.fail(devs, "devices", "must be a non-empty list");
  for (size_t i = 0; i < devs.size(); ++i) {
    const std::string ctx = "devices[" + std::to_string(i) + "]";
    const YAML::Node d = devs[i];
    r.onlyKeys(d, ctx, {"device_id", "geometry", "initial_position"});
    DeviceConfig dc;
    dc.device_id = r.requiredString(d, ctx, "device_id");
    if (dc.device_id.empty() || dc.device_id.size() > 31) r.fail(d, ctx + ".device_id", "must have 1..31 characters");
    for (const auto& other : cfg.devices)
      if (other.device_id == dc.device_id) r.fail(d, ctx + ".device_id", "duplicate device_id");
    if (d["geometry"].IsDefined())
      dc.geometry = camera::loadDeviceGeometry(resolveRelative(path, r.requiredString(d, ctx, "geometry")));
    if (d["initial_position"].IsDefined()) {
      const auto p = r.requiredNumbers(d, ctx, "initial_position", 3);
      dc.initial_position = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    cfg.devices.push_back(dc);
  }

  auto& s = cfg.settings;
  if (const YAML::Node n = root["segmentation"]; n.IsDefined()) {
    const std::string c = "segmentation";
    r.onlyKeys(n, c, {"threshold", "otsu_min", "otsu_max", "min_area_px", "max_area_px", "merge_gap_px",
                      "border_margin_px", "roi_margin_px", "full_frame_interval", "subpixel_centroid",
                      "subpixel_ramp"});
    auto& g = s.segmentation;
    if (n["threshold"].IsDefined() && n["threshold"].IsScalar() && n["threshold"].as<std::string>() == "otsu")
      g.threshold = -1;
    else
      g.threshold = r.number(n, c, "threshold", g.threshold, 1, 254);
    g.otsu_min = r.number(n, c, "otsu_min", g.otsu_min, 1, 254);
    g.otsu_max = r.number(n, c, "otsu_max", g.otsu_max, g.otsu_min, 254);
    g.min_area_px = r.number(n, c, "min_area_px", g.min_area_px, 1, 1e7);
    g.max_area_px = r.number(n, c, "max_area_px", g.max_area_px, g.min_area_px, 1e8);
    g.merge_gap_px = r.number(n, c, "merge_gap_px", g.merge_gap_px, 0, 200);
    g.border_margin_px = r.number(n, c, "border_margin_px", g.border_margin_px, -1, 100);
    g.subpixel_centroid = r.boolean(n, c, "subpixel_centroid", g.subpixel_centroid);
    g.subpixel_ramp = r.number(n, c, "subpixel_ramp", g.subpixel_ramp, 1, 127);
    s.roi_margin_px = r.number(n, c, "roi_margin_px", s.roi_margin_px, 0, 1000);
    s.full_frame_interval = r.integer(n, c, "full_frame_interval", s.full_frame_interval, 0, 100000);
  }
  if (const YAML::Node n = root["stereo"]; n.IsDefined()) {
    const std::string c = "stereo";
    r.onlyKeys(n, c, {"max_reprojection_px", "pixel_sigma_floor", "axis_sigma", "gate_px", "consistency_weight"});
    s.max_reprojection_px = r.number(n, c, "max_reprojection_px", s.max_reprojection_px, 0.1, 100);
    s.estimator.pixel_sigma_floor = r.number(n, c, "pixel_sigma_floor", s.estimator.pixel_sigma_floor, 0.01, 20);
    s.estimator.axis_sigma = r.number(n, c, "axis_sigma", s.estimator.axis_sigma, 1e-4, 1);
    s.gate_px = r.number(n, c, "gate_px", s.gate_px, 1, 500);
    s.estimator.consistency_weight = r.number(n, c, "consistency_weight", s.estimator.consistency_weight, 0, 10);
  }
  if (const YAML::Node n = root["tracker"]; n.IsDefined()) {
    const std::string c = "tracker";
    r.onlyKeys(n, c, {"process_noise", "initial_velocity_sigma", "mahalanobis_gate", "jump_tolerance",
                      "confirm_hits", "max_tentative_misses", "max_coast_time", "publish_coasting"});
    auto& t = s.tracker;
    t.process_noise = r.number(n, c, "process_noise", t.process_noise, 1e-15, 1);
    t.initial_velocity_sigma = r.number(n, c, "initial_velocity_sigma", t.initial_velocity_sigma, 1e-9, 1);
    t.mahalanobis_gate = r.number(n, c, "mahalanobis_gate", t.mahalanobis_gate, 0.1, 1e6);
    t.jump_tolerance = r.number(n, c, "jump_tolerance", t.jump_tolerance, 0, 0.1);
    t.confirm_hits = r.integer(n, c, "confirm_hits", t.confirm_hits, 1, 1000);
    t.max_tentative_misses = r.integer(n, c, "max_tentative_misses", t.max_tentative_misses, 0, 1000);
    t.max_coast_time = r.number(n, c, "max_coast_time", t.max_coast_time, 0, 3600);
    s.publish_coasting = r.boolean(n, c, "publish_coasting", s.publish_coasting);
  }
  if (const YAML::Node n = root["pose_gates"]; n.IsDefined()) {
    const std::string c = "pose_gates";
    r.requireMap(n, c);
    r.onlyKeys(n, c, {"workspace_min", "workspace_max", "max_speed", "jump_margin"});
    auto& gt = s.gates;
    const bool has_min = r.has(n, "workspace_min"), has_max = r.has(n, "workspace_max");
    if (has_min != has_max)
      r.fail(n, c + (has_min ? ".workspace_max" : ".workspace_min"), "workspace_min and workspace_max go together");
    if (has_min) {
      const Eigen::Vector3d lo = r.vec3(n, c, "workspace_min", gt.workspace_min);
      const Eigen::Vector3d hi = r.vec3(n, c, "workspace_max", gt.workspace_max);
      for (int i = 0; i < 3; ++i) {
        if (std::abs(lo[i]) > 1.0 || std::abs(hi[i]) > 1.0)
          r.fail(n[std::abs(lo[i]) > 1.0 ? "workspace_min" : "workspace_max"], c + ".workspace",
                 "bounds are in metres and must lie within +-1 m");
        if (!(lo[i] < hi[i]))
          r.fail(n["workspace_max"], c + ".workspace_max",
                 std::string("must exceed workspace_min on ") + "xyz"[i] + " (" + std::to_string(lo[i]) +
                     " >= " + std::to_string(hi[i]) + ")");
      }
      gt.workspace_min = lo;
      gt.workspace_max = hi;
    }
    // No zero or negative speed: a gate that rejects every motion would silently stop the localization.
    gt.max_speed = r.number(n, c, "max_speed", gt.max_speed, 1e-6, 1.0);
    gt.jump_margin = r.number(n, c, "jump_margin", gt.jump_margin, 0.0, 0.01);
  }
  if (const YAML::Node n = root["grouping"]; n.IsDefined()) {
    r.onlyKeys(n, "grouping", {"timeout"});
    cfg.group_timeout = r.number(n, "grouping", "timeout", cfg.group_timeout, 1e-3, 10);
  }
  if (const YAML::Node n = root["video"]; n.IsDefined()) {
    r.onlyKeys(n, "video", {"inputs", "frame_rate", "realtime"});
    cfg.video_frame_rate = r.number(n, "video", "frame_rate", 0, 0, 10000);
    cfg.video_realtime = r.boolean(n, "video", "realtime", true);
    if (const YAML::Node in = n["inputs"]; in.IsDefined()) {
      if (!in.IsSequence()) r.fail(in, "video.inputs", "must be a list (one per camera)");
      for (size_t i = 0; i < in.size(); ++i) {
        VideoInput v;
        // A list entry let yaml-cpp's own error out, a long digit string std::stoi's out_of_range (found by
        // tests/fuzz localization).
        const std::string key = "video.inputs[" + std::to_string(i) + "]";
        if (!in[i].IsScalar()) r.fail(in[i], key, "must be a file path or a V4L2 device index");
        const std::string txt = in[i].Scalar();
        if (!txt.empty() && txt.find_first_not_of("0123456789") == std::string::npos) {
          if (txt.size() > 6) r.fail(in[i], key, "device index " + txt + " too large");
          v.device = std::stoi(txt);
        } else {
          v.path = resolveRelative(path, txt);
        }
        cfg.video.push_back(v);
      }
    }
  }
  if (cfg.source == FrameSource::kVideo && cfg.video.size() != cfg.rig.cameras.size())
    r.fail(root["video"], "video.inputs", "source video needs one input per camera of " + cfg.cameras_file);
  return cfg;
}

}  // namespace rotamag::vision
