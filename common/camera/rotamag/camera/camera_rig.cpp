#include "rotamag/camera/camera_rig.h"

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "rotamag/config/yaml_reader.h"

namespace rotamag::camera {

namespace {

void readCameraFields(const YamlReader& r, const YAML::Node& n, const std::string& ctx, CameraModel& cam) {
  cam.camera_id = r.requiredString(n, ctx, "camera_id");
  cam.width = r.integer(n, ctx, "width", 0, 16, 8192);
  cam.height = r.integer(n, ctx, "height", 0, 16, 8192);
  if (!n["width"].IsDefined()) r.require(n, ctx, "width");
  if (!n["height"].IsDefined()) r.require(n, ctx, "height");
  const auto k = r.requiredNumbers(n, ctx, "camera_matrix", 9);
  const auto d = r.requiredNumbers(n, ctx, "distortion", 5);
  const auto rot = r.requiredNumbers(n, ctx, "rotation", 9);
  const auto tr = r.requiredNumbers(n, ctx, "translation", 3);
  for (int i = 0; i < 9; ++i) {
    cam.K.val[i] = k[i];
    cam.R.val[i] = rot[i];
  }
  for (int i = 0; i < 5; ++i) cam.distortion[i] = d[i];
  for (int i = 0; i < 3; ++i) cam.t[i] = tr[i];
  try {
    cam.validate();
  } catch (const ConfigError& e) {
    r.fail(n, ctx.empty() ? "camera" : ctx, e.what());
  }
}

void writeList(std::ostream& os, const char* key, const double* v, int n, const char* comment) {
  os << key << ": [";
  for (int i = 0; i < n; ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  if (comment && *comment) os << "   # " << comment;
  os << "\n";
}

}  // namespace

CameraModel loadCameraCalibration(const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root = loadYamlFile(path);
  r.onlyKeys(root, "", {"camera_id", "width", "height", "camera_matrix", "distortion", "rotation", "translation",
                        "rms_reprojection_error", "note"});
  CameraModel cam;
  readCameraFields(r, root, "", cam);
  return cam;
}

void saveCameraCalibration(const std::string& path, const CameraModel& cam, double rms, const std::string& note) {
  cam.validate();
  std::ofstream os(path);
  if (!os) throw ConfigError(path + ": cannot write file");
  os << std::setprecision(12);
  os << "# Camera calibration (OpenCV pinhole + k1 k2 p1 p2 k3), read by rotamag::camera::loadCameraCalibration.\n";
  os << "# x_cam = rotation * x_world + translation; pixels [px], translation [m].\n";
  os << "camera_id: " << cam.camera_id << "\n";
  os << "width: " << cam.width << "\nheight: " << cam.height << "\n";
  writeList(os, "camera_matrix", cam.K.val, 9, "K row-major [px]");
  writeList(os, "distortion", cam.distortion.val, 5, "k1 k2 p1 p2 k3");
  writeList(os, "rotation", cam.R.val, 9, "camera_R_world row-major");
  writeList(os, "translation", cam.t.val, 3, "camera_t_world [m]");
  if (rms >= 0) os << "rms_reprojection_error: " << rms << "   # [px]\n";
  if (!note.empty()) os << "note: \"" << note << "\"\n";
  if (!os) throw ConfigError(path + ": write failed");
}

int CameraRig::indexOf(const std::string& id) const {
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].model.camera_id == id) return static_cast<int>(i);
  return -1;
}

std::vector<CameraModel> CameraRig::models() const {
  std::vector<CameraModel> out;
  for (const auto& c : cameras) out.push_back(c.model);
  return out;
}

CameraRig loadCameraRig(const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root = loadYamlFile(path);
  r.onlyKeys(root, "", {"frame_rate", "cameras", "rendering"});
  CameraRig rig;
  rig.frame_rate = r.number(root, "", "frame_rate", 30.0, 0.1, 1000.0);
  if (const YAML::Node rn = root["rendering"]; rn.IsDefined()) {
    r.onlyKeys(rn, "rendering", {"background_level", "silhouette_level", "vignetting", "blur_sigma", "read_noise",
                                 "shot_noise_gain", "nominal_exposure_time", "seed"});
    auto& s = rig.render;
    s.background_level = r.number(rn, "rendering", "background_level", s.background_level, 1, 255);
    s.silhouette_level = r.number(rn, "rendering", "silhouette_level", s.silhouette_level, 0, 254);
    if (s.silhouette_level >= s.background_level)
      r.fail(rn, "rendering.silhouette_level", "must be darker than background_level (backlit)");
    s.vignetting = r.number(rn, "rendering", "vignetting", s.vignetting, 0, 0.9);
    s.blur_sigma = r.number(rn, "rendering", "blur_sigma", s.blur_sigma, 0, 10);
    s.read_noise = r.number(rn, "rendering", "read_noise", s.read_noise, 0, 50);
    s.shot_noise_gain = r.number(rn, "rendering", "shot_noise_gain", s.shot_noise_gain, 0, 10);
    s.nominal_exposure_time = r.number(rn, "rendering", "nominal_exposure_time", s.nominal_exposure_time, 1e-6, 1);
    s.seed = static_cast<uint64_t>(r.integer(rn, "rendering", "seed", 1, 0, 1 << 30));
  }
  const YAML::Node cams = r.require(root, "", "cameras");
  if (!cams.IsSequence() || cams.size() == 0) r.fail(cams, "cameras", "must be a non-empty list");
  std::set<std::string> ids;
  for (size_t i = 0; i < cams.size(); ++i) {
    const std::string ctx = "cameras[" + std::to_string(i) + "]";
    const YAML::Node c = cams[i];
    r.onlyKeys(c, ctx, {"camera_id", "calibration", "exposure_time", "width", "height", "camera_matrix",
                        "distortion", "rotation", "translation"});
    RigCamera rc;
    const std::string id = r.requiredString(c, ctx, "camera_id");
    if (c["calibration"].IsDefined()) {
      rc.calibration_file = resolveRelative(path, r.requiredString(c, ctx, "calibration"));
      rc.model = loadCameraCalibration(rc.calibration_file);
      if (rc.model.camera_id != id)
        r.fail(c, ctx + ".calibration", "file is for camera '" + rc.model.camera_id + "', not '" + id + "'");
    } else {
      readCameraFields(r, c, ctx, rc.model);
    }
    rc.exposure_time = r.number(c, ctx, "exposure_time", rig.render.nominal_exposure_time, 1e-6, 1.0);
    if (rc.exposure_time > 1.0 / rig.frame_rate)
      r.fail(c, ctx + ".exposure_time", "longer than the frame period 1/frame_rate");
    if (!ids.insert(id).second) r.fail(c, ctx + ".camera_id", "duplicate camera_id '" + id + "'");
    rig.cameras.push_back(rc);
  }
  return rig;
}

CameraRig defaultCameraRig() {
  // Two orthogonal lateral views of the 25 x 25 x 50 mm vial (seed ch.2 sec.4.1), 250 mm away, f = 8000 px:
  // 20 mm of workspace across 640 px (31 um/px) at the vial centre.
  CameraRig rig;
  const double d = 0.25, f = 8000.0;
  RigCamera c0;
  c0.model = lookAtCamera("camera0", {0, -d, 0}, {0, 0, 0}, {0, 0, -1}, f, 640, 480);
  c0.model.distortion = cv::Vec<double, 5>(-0.5, 0.0, 1e-4, -1e-4, 0.0);
  RigCamera c1;
  c1.model = lookAtCamera("camera1", {d, 0, 0}, {0, 0, 0}, {0, 0, -1}, f, 640, 480);
  c1.model.distortion = cv::Vec<double, 5>(-0.4, 0.0, -1e-4, 1e-4, 0.0);
  rig.cameras = {c0, c1};
  return rig;
}

}  // namespace rotamag::camera
