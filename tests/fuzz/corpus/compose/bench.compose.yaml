# The simulated ch.2 bench: plant simulator -> coil-current drive -> localization -> field planner, then the
# scenario job that flies seed ch.2 figs 6-8 in open loop and in closed loop and writes the table and the
# picture. Run with build/bin/rotamag-bench (docs/bench.md). Variables: ${ROTAMAG_BIN} (folder of
# rotamag-bench), ${ROTAMAG_CONFIG} (ROTAMAG_CONFIG_DIR or deploy/config), ${ROTAMAG_PLANT_CONFIG}
# (${ROTAMAG_CONFIG}/plant.yaml, or the copy rotamag-bench --viscosity-scale writes into --out),
# ${ROTAMAG_SOURCE}, ${ROTAMAG_OUT} (--out), ${ROTAMAG_DOMAIN_ID}, and any environment variable;
# ${NAME:-default} gives a default. Every service runs on the fresh DDS domain the launcher picked.
services:
  plant:
    command: ["${ROTAMAG_BIN}/rotamag-plant-sim", "--config", "${ROTAMAG_PLANT_CONFIG}"]
    ready: { topic_health: true, timeout: 30 }

  coil-drive:
    command: ["${ROTAMAG_BIN}/rotamag-coil-drive", "--config", "${ROTAMAG_CONFIG}/drive.yaml",
              "--coils", "${ROTAMAG_CONFIG}/coils.yaml"]
    depends_on: [plant]
    ready: { topic_health: true, timeout: 30 }

  # Camera frames (rendered by the plant when plant.yaml has `cameras:`) -> rotamag/device/pose. Optional: the
  # open-loop part needs no poses; without them the scenario skips the closed-loop part and says why.
  localization:
    command: ["${ROTAMAG_BIN}/rotamag-localization", "--config", "${ROTAMAG_CONFIG}/localization.yaml"]
    depends_on: [plant]
    ready: { topic_health: true, timeout: 30 }
    optional: true

  field-planner:
    command: ["${ROTAMAG_BIN}/rotamag-field-planner", "--config", "${ROTAMAG_CONFIG}/planner.yaml"]
    depends_on: [coil-drive, localization]
    ready: { topic_health: true, timeout: 30 }

  scenario:
    command: ["${ROTAMAG_BIN}/rotamag-scenario", "--scenario", "${ROTAMAG_SOURCE}/deploy/scenarios/ch2.yaml",
              "--out", "${ROTAMAG_OUT}"]
    depends_on: [field-planner]
    job: true
    stop_timeout: 15   # on Ctrl-C it still writes the CSV files, the table and the picture
