# The simulated permanent-magnet bench (seed ch.4-5): plant simulator (actuator magnet on a robot + the rolling
# sphere on a floor, plant_magnet.yaml) -> actuator-motor drive -> (localization) -> field planner (rig: magnet),
# then the scenario job that flies deploy/scenarios/ch4.yaml and writes the table and the picture. Run with
#   build/bin/rotamag-bench --rig magnet [--sim-clock] [--out DIR]
# (docs/bench.md "The magnet bench"); --rig magnet makes ${ROTAMAG_PLANT_CONFIG} default to
# ${ROTAMAG_CONFIG}/plant_magnet.yaml and the simulated clock's lock-step wait for motor-drive, field-planner and
# scenario. Variables as in bench.compose.yaml.
services:
  plant:
    command: ["${ROTAMAG_BIN}/rotamag-plant-sim", "--config", "${ROTAMAG_PLANT_CONFIG}"]
    ready: { topic_health: true, timeout: 30 }

  motor-drive:
    command: ["${ROTAMAG_BIN}/rotamag-motor-drive", "--config", "${ROTAMAG_CONFIG}/motor_drive.yaml"]
    depends_on: [plant]
    ready: { topic_health: true, timeout: 30 }

  # Camera frames of the magnet rig -> rotamag/device/pose. Off by default: the rig's cameras
  # (cameras_magnet.yaml) frame a 60 x 60 mm floor, and the ch.4 rows roll the sphere 100-300 mm. With
  # ROTAMAG_MAGNET_LOCALIZATION=localization_magnet.yaml the localization runs (rows that leave the view lose
  # their poses and stop); without it (the file missing, the service exits) the scenario relays the plant's
  # ground truth as the device pose and says so in the table.
  localization:
    command: ["${ROTAMAG_BIN}/rotamag-localization", "--config",
              "${ROTAMAG_CONFIG}/${ROTAMAG_MAGNET_LOCALIZATION:-none}"]
    depends_on: [plant]
    ready: { topic_health: true, timeout: 30 }
    optional: true

  field-planner:
    # ROTAMAG_MAGNET_PLANNER: another planner file of ${ROTAMAG_CONFIG} for another plant's device (e.g. the capsule's)
    command: ["${ROTAMAG_BIN}/rotamag-field-planner", "--config",
              "${ROTAMAG_CONFIG}/${ROTAMAG_MAGNET_PLANNER:-planner_magnet.yaml}"]
    depends_on: [motor-drive, localization]
    ready: { topic_health: true, timeout: 30 }

  scenario:
    command: ["${ROTAMAG_BIN}/rotamag-magnet-scenario",
              "--scenario", "${ROTAMAG_SOURCE}/deploy/scenarios/ch4.yaml",
              "--plant", "${ROTAMAG_PLANT_CONFIG}",
              "--localization-config", "${ROTAMAG_CONFIG}/${ROTAMAG_MAGNET_LOCALIZATION:-none}",
              "--out", "${ROTAMAG_OUT}"]
    depends_on: [field-planner]
    job: true
    stop_timeout: 15   # on Ctrl-C it still writes the CSV files, the table and the picture
