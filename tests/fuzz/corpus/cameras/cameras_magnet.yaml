# cameras_magnet.yaml — the camera rig of the permanent-magnet bench (seed ch.4 sec.III, fig.4(a)): a stereo pair
# of Basler A602FC cameras with 4.5 mm fixed-focal-length lenses at 30 frames/s, framing the ~60 x 60 mm tank
# floor and the 22.2 mm lumen (~100 mm long, along x) from the front, both looking down at 45 deg so that the
# actuator magnet (25.4 mm cylinder, up to 150 mm above the device) stays out of their lines of sight. The tank
# floor is a light panel and the lumen clear PVC, so the devices are dark silhouettes on a bright background as
# in the coil rig. Same keys as cameras.yaml (rotamag::camera::loadCameraRig); docs/vision.md "The magnet rig".
frame_rate: 30            # [frames/s] (seed: 30 frames/s)

cameras:
  - camera_id: camera_left      # from the front left (-85, -85, 130) mm
    calibration: cameras_magnet/camera_left.yaml
    exposure_time: 4.0e-3       # [s]
  - camera_id: camera_right     # from the front right (85, -85, 130) mm
    calibration: cameras_magnet/camera_right.yaml
    exposure_time: 4.0e-3

rendering:
  background_level: 210   # light panel [DN] at the image centre and the nominal exposure
  silhouette_level: 35    # opaque device [DN]
  vignetting: 0.2         # a short lens vignettes more than the coil rig's macro lens
  blur_sigma: 0.7         # optical blur [px]
  read_noise: 1.5         # [DN] sigma
  shot_noise_gain: 0.05   # shot-noise variance per DN of signal
  nominal_exposure_time: 4.0e-3   # [s]
  seed: 3                 # noise RNG seed (reproducible frames)
