# The simulated ch.2 bench: plant simulator -> coil-current drive -> localization -> field planner, then the
# scenario job that flies seed ch.2 figs 6-8 in open loop and in closed loop and writes the table and the
# picture. One file, two runners (docs/deploy.md):
#   build/bin/rotamag-bench                                   # native (docs/bench.md)
#   docker build -f deploy/Dockerfile -t rotamag-bench .      # where a container engine runs
#   ROTAMAG_OUT=/tmp/bench-out docker compose -f deploy/bench.compose.yaml up --exit-code-from scenario
# It is a valid Docker Compose file: the bench's own settings (readiness rule, job, optional) are in each
# service's `x-rotamag` extension, which Docker Compose ignores; rotamag-bench reads them, honours the compose
# keys (command, environment, depends_on, stop_grace_period) and ignores the container-only ones.
# Variables: ${ROTAMAG_BIN} (folder of rotamag-bench), ${ROTAMAG_CONFIG} (ROTAMAG_CONFIG_DIR or deploy/config),
# ${ROTAMAG_PLANT_CONFIG} (${ROTAMAG_CONFIG}/plant.yaml, or the copy rotamag-bench --viscosity-scale writes into
# --out), ${ROTAMAG_SOURCE}, ${ROTAMAG_OUT} (--out), ${ROTAMAG_DOMAIN_ID}, ${ROTAMAG_SCENARIO} (--scenario, default
# deploy/scenarios/ch2.yaml), ${ROTAMAG_SCENARIO_SCALE},
# ${ROTAMAG_CLOCK}, and any environment variable; ${NAME:-default} gives a default. rotamag-bench defines every
# ROTAMAG_ variable used here, so the defaults are the container's paths (deploy/Dockerfile) and only
# Docker Compose uses them. Every service runs on the DDS domain the launcher picked (under Docker Compose:
# ROTAMAG_DOMAIN_ID, default 0).

# What every service shares: the image, the host's network, IPC and PID namespaces (Fast DDS's loopback UDP and
# shared-memory transports between the containers, unique GUIDs: docs/deploy.md), the output folder at the same
# path inside and out, and the variables the native launcher exports to its services.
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
    ROTAMAG_PLANT_CONFIG: "${ROTAMAG_PLANT_CONFIG:-/opt/rotamag/deploy/config/plant.yaml}"
    ROTAMAG_SCENARIO_SCALE: "${ROTAMAG_SCENARIO_SCALE:-1}"
    ROTAMAG_VISCOSITY_SCALE: "${ROTAMAG_VISCOSITY_SCALE:-1}"
    ROTAMAG_CLOCK: "${ROTAMAG_CLOCK:-wall}"
    ROTAMAG_LOCKSTEP_WAIT: "${ROTAMAG_LOCKSTEP_WAIT:-coil-drive,field-planner,scenario}"

services:
  plant:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-plant-sim",
              "--config", "${ROTAMAG_PLANT_CONFIG:-/opt/rotamag/deploy/config/plant.yaml}"]
    x-rotamag: { ready: { topic_health: true, timeout: 30 } }

  coil-drive:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-coil-drive",
              "--config", "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/drive.yaml",
              "--coils", "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/coils.yaml", "--realtime"]
    depends_on: [plant]
    x-rotamag: { ready: { topic_health: true, timeout: 30 } }

  # Camera frames (rendered by the plant when plant.yaml has `cameras:`) -> rotamag/device/pose. Optional: the
  # open-loop part needs no poses; without them the scenario skips the closed-loop part and says why.
  localization:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-localization",
              "--config", "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/localization.yaml"]
    depends_on: [plant]
    x-rotamag: { ready: { topic_health: true, timeout: 30 }, optional: true }

  field-planner:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-field-planner",
              "--config", "${ROTAMAG_CONFIG:-/opt/rotamag/deploy/config}/planner.yaml", "--realtime"]
    depends_on: [coil-drive, localization]
    x-rotamag: { ready: { topic_health: true, timeout: 30 } }

  scenario:
    <<: *service
    command: ["${ROTAMAG_BIN:-/opt/rotamag/build/bin}/rotamag-scenario",
              "--scenario", "${ROTAMAG_SCENARIO:-/opt/rotamag/deploy/scenarios/ch2.yaml}",
              "--out", "${ROTAMAG_OUT:-/tmp/rotamag-bench-out}"]
    depends_on: [field-planner]
    stop_grace_period: 15s   # on Ctrl-C it still writes the CSV files, the table and the picture
    x-rotamag: { job: true }
