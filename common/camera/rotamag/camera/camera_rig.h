#pragma once
// Camera files: one calibration YAML per camera (deploy/config/cameras/<id>.yaml, written by
// calibrateCameraFromImages) and the rig file deploy/config/cameras.yaml that lists the cameras, their frame
// rate and exposure, and how simulated cameras render (backlight, silhouette, vignetting, blur, noise).
#include <cstdint>
#include <string>
#include <vector>

#include "rotamag/camera/camera_model.h"

namespace rotamag::camera {

// Throws ConfigError naming the file, line and key.
CameraModel loadCameraCalibration(const std::string& path);
// `rms` < 0 is not written. Throws ConfigError if the file cannot be written.
void saveCameraCalibration(const std::string& path, const CameraModel& cam, double rms = -1.0,
                           const std::string& note = "");

// How a simulated camera forms its image (seed ch.2 sec.4.1: a backlit vial -> a dark silhouette).
struct RenderSettings {
  double background_level = 220.0;   // backlight grey level at the image centre and nominal exposure [DN]
  double silhouette_level = 30.0;    // grey level of the opaque device [DN]
  double vignetting = 0.15;          // relative fall-off of the backlight at the image corners
  double blur_sigma = 0.8;           // Gaussian blur (focus, optics) [px]; 0 = none
  double read_noise = 1.5;           // read noise sigma [DN]
  double shot_noise_gain = 0.05;     // shot noise variance per DN of signal [DN]
  double nominal_exposure_time = 2e-3;  // exposure at which the levels above hold [s]
  uint64_t seed = 1;                 // noise RNG seed
};

struct RigCamera {
  CameraModel model;
  std::string calibration_file;      // resolved path ("" if given inline)
  double exposure_time = 2e-3;       // [s]; intensities scale with exposure_time / nominal_exposure_time
};

struct CameraRig {
  double frame_rate = 30.0;          // [frames/s] (simulated cameras: up to 1000)
  std::vector<RigCamera> cameras;
  RenderSettings render;

  int indexOf(const std::string& camera_id) const;  // -1 if unknown
  std::vector<CameraModel> models() const;
};

CameraRig loadCameraRig(const std::string& path);
// The shipped two-camera rig without reading any file (same numbers as deploy/config/cameras.yaml).
CameraRig defaultCameraRig();

}  // namespace rotamag::camera
