# localization_magnet.yaml — rotamag-localization for the permanent-magnet bench (seed ch.4): the stereo pair of
# cameras_magnet.yaml -> poses of the rolling sphere (its centre; no axis: a uniform sphere shows none, so
# axis_valid = false and the axis is zero on rotamag/device/pose). Same keys as localization.yaml
# (rotamag::vision::loadLocalizationConfig); the numbers are for this rig's scale: 0.37 mm/px at the workspace
# centre, a 12.7 mm sphere ~ 34 px across (~ 900 px^2). docs/vision.md "The magnet rig".
source: dds
cameras_file: cameras_magnet.yaml
use_calibration_topic: true

devices:
  - device_id: sphere1
    geometry: devices/rolling_sphere.yaml   # type rolling_sphere: a ball of its sphere.radius
    initial_position: [0, 0, 6.35e-3]       # resting on the floor below the magnet (plant_magnet.yaml)

segmentation:
  threshold: 110            # between the vignetted panel (~170..210) and the silhouette (~35)
  otsu_min: 50
  otsu_max: 170
  min_area_px: 150          # a sphere at the far corner is ~ 500 px^2; specks and the lumen's edges are smaller
  max_area_px: 40000        # a capsule side-on (~ 30 x 120 px) fits; a hand over the panel does not
  merge_gap_px: 2           # one convex silhouette per device: nothing to merge
  border_margin_px: 2
  subpixel_centroid: true   # grey-level centroid: edge pixels weighted by darkness (the binary one is quantized)
  subpixel_ramp: 60         # [DN] weights ramp over threshold -+ this (50..170)
  roi_margin_px: 20
  full_frame_interval: 15

stereo:
  max_reprojection_px: 3    # the perspective-corrected centre reprojects within ~0.01 px; false pairs do not
  pixel_sigma_floor: 0.05   # [px] centroid noise of a ~ 900 px^2 disc, grey-level centroid (measured ~0.015 px)
  axis_sigma: 0.03          # [rad] (capsules)
  gate_px: 20
  consistency_weight: 0.05

tracker:
  process_noise: 1.0e-5     # [m^2/s^3]: the sphere starts and stops rolling (~ 13 mm/s at 2 rad/s) within ~1 s
  initial_velocity_sigma: 20.0e-3   # [m/s]
  mahalanobis_gate: 16.27   # chi-square 3 dof, 99.9 %
  jump_tolerance: 2.0e-3    # [m] ~ 5 px
  confirm_hits: 3
  max_tentative_misses: 2
  max_coast_time: 1.0       # [s]
  publish_coasting: true

pose_gates:                 # the device's centre: the 60 x 60 mm tank floor and the 22.2 mm x ~100 mm lumen on it
  workspace_min: [-0.055, -0.035, -0.002]   # [m] x along the lumen (+-50 mm), y across the tank (+-30 mm) + margin
  workspace_max: [0.055, 0.035, 0.030]      #     z: centres from the floor to the lumen's top (22.2 mm) + margin
  max_speed: 0.05           # [m/s] the fastest device here (sphere at 2 rad/s: 13 mm/s; capsule: 6 mm/s) x 4
  jump_margin: 1.0e-3       # [m]

grouping:
  timeout: 0.1
