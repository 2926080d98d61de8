# The simulated permanent-magnet bench (seed ch.4-5): plant simulator (actuator magnet on a robot + the rolling
# sphere on a floor, plant_magnet.yaml) -> actuator-motor drive -> (localization) -> field planner (rig: magnet),
# then the scenario job that flies deploy/scenarios/ch4.yaml and writes the table and the picture. Run with
#   build/bin/rotamag-bench --rig magnet [--sim-clock] [--out DIR]
# (docs/bench.md "The magnet bench"); --rig magnet makes ${ROTAMAG_PLANT_CONFIG} default to
# ${ROTAMAG_CONFIG}/plant_magnet.yaml and the simulated clock's lock-step wait for motor-drive, field-planner and
# scenario. Where a container engine runs (docs/deploy.md):
#   docker build -f deploy/Dockerfile -t rotamag-bench .
#   ROTAMAG_OUT=/tmp/bench-out docker compose -f deploy/bench_magnet.compose.yaml up --exit-code-from scenario
# A valid Docker Compose file; variables, x-rotamag and the container keys as in bench.compose.yaml.

x-rotamag-service: &service
  image: rotamag-bench
  build: { context: .., dockerfile: deploy/Dockerfile }
  network_mode: host
  ipc: host
  pid: host
  volumes: ["${ROTAMAG_OUT:-/tmp/rotamag-bench-out}:${ROTAMAG_OUT:-/tmp/rotamag-bench-out}"]
  environment:
    ROTAMAG_DOMAIN_ID: "${ROTAMAG_DOMAIN_ID:-0}"
    ROTAMAG_OUT: "${ROTAMAG_OUT:-/tmp/rotamag-bench-out}"
    ROTAMAG_SOURCE: "${ROTAMAG_SOURCE:-/opt/rotamag}"
    ROTAMAG_CONFIG_DIR: "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}"
    ROTAMAG_PLANT_CONFIG: "${ROTAMAG_PLANT_CONFIG:-/opt/rotamag/deploy/config/plant_magnet.yaml}"
    ROTAMAG_SCENARIO_SCALE: "${ROTAMAG_SCENARIO_SCALE:-1}"
    ROTAMAG_VISCOSITY_SCALE: "${ROTAMAG_VISCOSITY_SCALE:-1}"
    ROTAMAG_CLOCK: "${ROTAMAG_CLOCK:-wall}"
    ROTAMAG_LOCKSTEP_WAIT: "${ROTAMAG_LOCKSTEP_WAIT:-motor-drive,field-planner,scenario}"

services:
  plant:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-plant-sim",
              "--config", "${ROTAMAG_PLANT_CONFIG:-/opt/rotamag/deploy/config/plant_magnet.yaml}"]
    x-rotamag: { ready: { topic_health: true, timeout: 30 } }

  motor-drive:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-motor-drive",
              "--config", "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/motor_drive.yaml", "--realtime"]
    depends_on: [plant]
    x-rotamag: { ready: { topic_health: true, timeout: 30 } }

  # Camera frames of the magnet rig -> rotamag/device/pose. Off by default: the rig's cameras
  # (cameras_magnet.yaml) frame a 60 x 60 mm floor, and the ch.4 rows roll the sphere 100-300 mm. With
  # ROTAMAG_MAGNET_LOCALIZATION=localization_magnet.yaml the localization runs (rows that leave the view lose
  # their poses and stop); without it (the file missing, the service exits) the scenario relays the plant's
  # ground truth as the device pose and says so in the table.
  localization:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-localization", "--config",
              "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/${ROTAMAG_MAGNET_LOCALIZATION:-none}"]
    depends_on: [plant]
    x-rotamag: { ready: { topic_health: true, timeout: 30 }, optional: true }

  field-planner:
    <<: *service
    # ROTAMAG_MAGNET_PLANNER: another planner file of ${ROTAMAG_CONFIG} for another plant's device (e.g. the capsule's)
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-field-planner", "--config",
              "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/${ROTAMAG_MAGNET_PLANNER:-planner_magnet.yaml}",
              "--realtime"]
    depends_on: [motor-drive, localization]
    x-rotamag: { ready: { topic_health: true, timeout: 30 } }

  scenario:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-magnet-scenario",
              "--scenario", "${ROTAMAG_SCENARIO:-/opt/rotamag/deploy/scenarios/ch4.yaml}",
              "--plant", "${ROTAMAG_PLANT_CONFIG:-/opt/rotamag/deploy/config/plant_magnet.yaml}",
              "--localization-config",
              "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/${ROTAMAG_MAGNET_LOCALIZATION:-none}",
              "--out", "${ROTAMAG_OUT:-/tmp/rotamag-bench-out}"]
    depends_on: [field-planner]
    stop_grace_period: 15s   # on Ctrl-C it still writes the CSV files, the table and the picture
    x-rotamag: { job: true }
