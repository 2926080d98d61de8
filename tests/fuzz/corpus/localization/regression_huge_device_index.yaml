# localization.yaml — rotamag-localization: frames -> device poses (rotamag/device/pose).
# Read by rotamag::vision::loadLocalizationConfig (services/localization/lib/rotamag/vision/localization_config.h);
# paths are relative to this file; unknown keys are rejected. Pipeline and numbers: docs/vision.md.
source: video
cameras_file: cameras.yaml
use_calibration_topic: true # calibrations published on rotamag/camera/calibration replace the file's

devices:
  - device_id: swimmer1
    # The device file, read (every key validated) by the reader the plant uses too, rotamag::loadDeviceFile
    # (common/config); the localization takes its helix turns/radius/pitch/filament and head radius/offset.
    geometry: devices/swimmer.yaml
    # initial_position: [0, 0, 0]    # with several devices: the confirmed track nearest this gets the ID

segmentation:
  threshold: 125            # grey level between backlight (~220) and silhouette (~30); or "otsu"
  otsu_min: 50
  otsu_max: 170
  min_area_px: 15
  max_area_px: 60000
  merge_gap_px: 5           # head and helix need not touch (3-D gap 0.1 mm ~ 3 px): blobs this close form one device
  roi_margin_px: 30         # regions of interest around predicted tracks
  full_frame_interval: 15   # full-frame search for new devices every this many frame sets while tracking

stereo:
  max_reprojection_px: 6    # epipolar / model consistency of a stereo pair
  pixel_sigma_floor: 0.3    # [px] centroid noise floor in the covariance
  axis_sigma: 0.03          # [rad]
  gate_px: 25               # image gate around a track's predicted centroid
  consistency_weight: 0.05  # head-side choice: cost per unit chi^2 of the centroid rays (0 = planes/extents alone;
                            # needed when one view sees the axis nearly end-on, docs/vision.md "Every orientation")

tracker:
  process_noise: 1.0e-8     # white-acceleration PSD [m^2/s^3]: ~60 um position sigma after 1 s of coasting
  initial_velocity_sigma: 5.0e-3   # [m/s]
  mahalanobis_gate: 16.27   # chi-square 3 dof, 99.9 %
  jump_tolerance: 0.5e-3    # [m]
  confirm_hits: 3
  max_tentative_misses: 2
  max_coast_time: 3.0       # [s] devices crossing can stay merged in both views for ~1.5 s
  publish_coasting: true    # publish predicted poses (confidence < 0.6) while a device is merged/occluded

pose_gates:                 # poses no device can have are never published (health: rejected_poses_workspace, _jump)
  workspace_min: [-0.0125, -0.0125, -0.025]   # [m] O_h box: the 25 x 25 x 50 mm vial about the workspace centre
  workspace_max: [0.0125, 0.0125, 0.025]      #     (estimates outside it are neither used nor published)
  max_speed: 5.0e-3         # [m/s] fastest plausible motion (seed swimmer: < 1 mm/s); a pose further from the
  jump_margin: 0.3e-3       # [m]   track's last published one than max_speed * dt + jump_margin is withheld

grouping:
  timeout: 0.1              # [s] frames of one exposure instant (same stamp) are waited for this long

video:                      # used with source: video
  inputs: [99999999999999, 1]
  frame_rate: 0             # 0 = the file's own rate
  realtime: true            # pace files at their frame rate
