# cameras.yaml — the camera rig: which cameras, their calibration files, frame rate and exposure, and how the
# plant simulator renders them (seed ch.2 sec.4.1: a lateral camera on the backlit 25 x 25 x 50 mm vial gives a
# dark silhouette on a bright background). Read by rotamag::camera::loadCameraRig
# (common/camera/rotamag/camera/camera_rig.h); unknown keys are rejected.
frame_rate: 30            # [frames/s]; simulated cameras render >= 120 frames/s on one core (docs/vision.md)

cameras:
  - camera_id: camera0    # lateral view along +y
    calibration: cameras/camera0.yaml
    exposure_time: 2.0e-3 # [s], <= 1 / frame_rate
  - camera_id: camera1    # orthogonal lateral view along -x
    calibration: cameras/camera1.yaml
    exposure_time: 2.0e-3

rendering:
  background_level: 220   # backlight [DN] at the image centre and the nominal exposure
  silhouette_level: 30    # opaque device [DN]
  vignetting: 0.15        # relative fall-off of the backlight at the corners
  blur_sigma: 0.8         # optical blur [px]
  read_noise: 1.5         # [DN] sigma
  shot_noise_gain: 0.05   # shot-noise variance per DN of signal -> ~3.6 DN sigma on the backlight
  nominal_exposure_time: 2.0e-3   # [s] the levels above hold at this exposure; they scale with exposure_time
  seed: 1                 # noise RNG seed (reproducible frames)
