# Multi-process integration tests: real service executables on a per-test DDS domain.
add_library(rotamag_test_support STATIC support/service_process.cpp support/bench_stack.cpp support/magnet_stack.cpp
            support/lab_network.cpp support/packet_capture.cpp support/soak.cpp)
target_include_directories(rotamag_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_test_support PUBLIC rotamag_dds rotamag_cli_lib rotamag_planner yaml-cpp)
target_compile_definitions(rotamag_test_support PUBLIC
  ROTAMAG_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  ROTAMAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ROTAMAG_TEST_SCRATCH_DIR="${CMAKE_BINARY_DIR}/test-scratch")

add_executable(integration_helmholtz helmholtz_bench_test.cpp)
target_link_libraries(integration_helmholtz PRIVATE rotamag_test_support GTest::gtest_main)
foreach(svc rotamag-plant-sim rotamag-coil-drive rotamag-field-planner)
  if(TARGET ${svc})
    add_dependencies(integration_helmholtz ${svc})
  endif()
endforeach()

# One ctest entry per test case, each on its own DDS domain (base + index), so they can run in parallel. Two
# build trees testing at once on one machine take different bases (-DROTAMAG_INTEGRATION_DOMAIN_BASE=...).
# 130 + ~62 cases stays below the unit DDS tests' 200..232 (tests/unit/dds/dds_test_env.h, test_topic_timing.cpp).
set(ROTAMAG_INTEGRATION_DOMAIN_BASE 130 CACHE STRING "first DDS domain of the integration tests")
set(ROTAMAG_INTEGRATION_DOMAIN ${ROTAMAG_INTEGRATION_DOMAIN_BASE})
function(rotamag_integration_test exe name)
  math(EXPR dom "${ROTAMAG_INTEGRATION_DOMAIN} + 1")
  set(ROTAMAG_INTEGRATION_DOMAIN ${dom} PARENT_SCOPE)
  add_test(NAME ${exe}.${name} COMMAND ${exe} --gtest_filter=${name})
  set_tests_properties(${exe}.${name} PROPERTIES ENVIRONMENT "ROTAMAG_DOMAIN_ID=${dom}" LABELS integration TIMEOUT 300)
endfunction()

foreach(t HelmholtzBench.HorizontalVelocityMatchesCommand HelmholtzBench.HoverHoldsAltitude
          HelmholtzBench.ThirtyDegreesDownGoesDown HelmholtzBench.PlannerKilledDriveRampsToZero
          HelmholtzBench.BadSetpointRejected HelmholtzBench.DescentAroundFreeSinkingKeepsTheAxis)
  rotamag_integration_test(integration_helmholtz ${t})
endforeach()

# Closed loop over cameras and localization (needs rotamag-localization).
if(TARGET rotamag-localization)
  add_executable(integration_closed_loop closed_loop_test.cpp)
  target_link_libraries(integration_closed_loop PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_closed_loop rotamag-plant-sim rotamag-coil-drive rotamag-field-planner rotamag-localization)
  foreach(t ClosedLoop.LocalizationMatchesGroundTruth ClosedLoop.ViscosityFifteenPercentHigh ClosedLoop.ViscosityFifteenPercentLow ClosedLoop.LocalizationLostStopsMotion
            ClosedLoop.GoalWithoutHoldStopsOnArrival ClosedLoop.HalfSizeSwimmerViscosityLow
            ClosedLoop.MeasuredSwimmerViscosityHigh)
    rotamag_integration_test(integration_closed_loop ${t})
  endforeach()
endif()

# The magnet rig's cameras: plant (plant_magnet.yaml) + localization (localization_magnet.yaml), the rolling sphere.
if(TARGET rotamag-localization)
  add_executable(integration_magnet_cameras magnet_cameras_test.cpp)
  target_link_libraries(integration_magnet_cameras PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_magnet_cameras rotamag-plant-sim rotamag-localization)
  rotamag_integration_test(integration_magnet_cameras MagnetCameras.RollingSpherePosesMatchGroundTruth)
  set_tests_properties(integration_magnet_cameras.MagnetCameras.RollingSpherePosesMatchGroundTruth PROPERTIES
                       RESOURCE_LOCK stack)
endif()

# The simulated clock: determinism, paced vs simulated physics, a stalled drive stalls the clock.
if(TARGET rotamag-localization)
  add_executable(integration_sim_clock sim_clock_test.cpp)
  target_link_libraries(integration_sim_clock PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_sim_clock rotamag-plant-sim rotamag-coil-drive rotamag-field-planner rotamag-localization)
  foreach(t SimulatedClock.RepeatedRunsAreIdentical SimulatedClock.PacedAndSimulatedGiveTheSamePhysics
            SimulatedClock.StalledDriveStallsTheClock)
    rotamag_integration_test(integration_sim_clock ${t})
  endforeach()
endif()

# Field continuity (issue 12, docs/drive.md "Streamed output"): the coil drive SIGSTOPped on the wall clock. Paced
# stacks judged on physics: each runs alone on the machine (RUN_SERIAL), a starved loop is the machine's error.
add_executable(integration_field_continuity field_continuity_test.cpp)
target_link_libraries(integration_field_continuity PRIVATE rotamag_test_support GTest::gtest_main)
add_dependencies(integration_field_continuity rotamag-plant-sim rotamag-coil-drive rotamag-field-planner)
foreach(t FieldContinuity.ShortDriveStallsDoNotMoveTheHover FieldContinuity.PlainCommandsSinkDuringTheSameStalls
          FieldContinuity.LongDriveStallGoesToZeroAndResumesCleanly)
  rotamag_integration_test(integration_field_continuity ${t})
  set_tests_properties(integration_field_continuity.${t} PROPERTIES RUN_SERIAL TRUE COST 1000)
endforeach()

# Process hygiene: data-sharing files of SIGKILLed services, a killed drive never kills the plant, services dying
# with the test.
add_executable(integration_process_hygiene process_hygiene_test.cpp)
target_link_libraries(integration_process_hygiene PRIVATE rotamag_test_support GTest::gtest_main)
add_dependencies(integration_process_hygiene rotamag-plant-sim rotamag-coil-drive)
foreach(t ProcessHygiene.OnlyUnusedFilesOfTheKilledProcessAreRemoved ProcessHygiene.KilledDriveNeverTakesThePlantWithIt
          ProcessHygiene.ServiceDiesWithKilledTestProcess)
  rotamag_integration_test(integration_process_hygiene ${t})
endforeach()

# The physics tests run on the simulated clock (StackOptions::sim_clock, docs/decisions.md): lock-step makes their
# results independent of the machine's load, and two stacks may run at once (measured: both closed-loop +-15 %
# tests side by side, 100 s each, the same figures as alone). A simulated stack is CPU-bound by design, though, so
# on two cores two of them finish no sooner than one after the other: the stacks take turns (RESOURCE_LOCK stack)
# beside the unit tests, which keeps each stack's wall time short and the suite's tail predictable. The
# paced-vs-simulated comparison also flies a paced stack: it runs alone.
set(ROTAMAG_STACK_TESTS
    integration_helmholtz.HelmholtzBench.HorizontalVelocityMatchesCommand integration_helmholtz.HelmholtzBench.HoverHoldsAltitude
    integration_helmholtz.HelmholtzBench.ThirtyDegreesDownGoesDown integration_helmholtz.HelmholtzBench.PlannerKilledDriveRampsToZero
    integration_helmholtz.HelmholtzBench.BadSetpointRejected integration_helmholtz.HelmholtzBench.DescentAroundFreeSinkingKeepsTheAxis)
if(TARGET rotamag-localization)
  list(APPEND ROTAMAG_STACK_TESTS integration_closed_loop.ClosedLoop.LocalizationMatchesGroundTruth
       integration_closed_loop.ClosedLoop.ViscosityFifteenPercentHigh integration_closed_loop.ClosedLoop.ViscosityFifteenPercentLow
       integration_closed_loop.ClosedLoop.GoalWithoutHoldStopsOnArrival integration_closed_loop.ClosedLoop.LocalizationLostStopsMotion
       integration_closed_loop.ClosedLoop.HalfSizeSwimmerViscosityLow
       integration_sim_clock.SimulatedClock.RepeatedRunsAreIdentical integration_sim_clock.SimulatedClock.StalledDriveStallsTheClock
       integration_sim_clock.SimulatedClock.PacedAndSimulatedGiveTheSamePhysics)
  # Its paced half must not share the two cores with anything (RUN_SERIAL): a starved paced loop is the machine's
  # error, not the code's.
  set_tests_properties(integration_sim_clock.SimulatedClock.PacedAndSimulatedGiveTheSamePhysics PROPERTIES
                       COST 1000 RUN_SERIAL TRUE)
endif()
set_tests_properties(${ROTAMAG_STACK_TESTS} PROPERTIES RESOURCE_LOCK stack)

# The actuator-motor drive alone: setpoints in, magnet commands out, watchdog retract (no plant needed).
if(TARGET rotamag-motor-drive)
  add_executable(integration_motor_drive motor_drive_test.cpp)
  target_link_libraries(integration_motor_drive PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_motor_drive rotamag-motor-drive)
  rotamag_integration_test(integration_motor_drive MotorDriveProcess.FollowsSetpointsAndRetractsWhenTheStreamStops)
endif()

# The permanent-magnet rig: plant (magnet + rolling sphere), motor drive, field planner (rig: magnet).
if(TARGET rotamag-motor-drive)
  add_executable(integration_magnet_rig magnet_rig_test.cpp)
  target_link_libraries(integration_magnet_rig PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_magnet_rig rotamag-plant-sim rotamag-motor-drive rotamag-field-planner)
  foreach(t MagnetRig.RelativePlacementRollsTheSphereWithTheFieldAxisHeld MagnetRig.TrajectoryDetourKeepsTheFieldAxisAndTheSpeed
            MagnetRig.PlannerKilledDriveRetracts MagnetRig.RetractSpinsFarAboveStepOutAndTheMeanForceVanishes
            MagnetRig.LateralLawForceMatchesTheSpinLaw
            MagnetRig.LateralSearchStaysSynchronousAndPullsLess MagnetRig.CapsuleInTheLumenAtTheSeedPositions
            MagnetRig.CurvedLumenWithAFixedActuatorAxis)
    rotamag_integration_test(integration_magnet_rig ${t})
    set_tests_properties(integration_magnet_rig.${t} PROPERTIES RESOURCE_LOCK stack)
  endforeach()
endif()

# The magnet bench end to end: rotamag-bench --rig magnet --sim-clock flies deploy/scenarios/ch4.yaml.
if(TARGET rotamag-motor-drive)
  add_executable(integration_magnet_bench magnet_bench_test.cpp)
  target_link_libraries(integration_magnet_bench PRIVATE rotamag_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
  add_dependencies(integration_magnet_bench rotamag-bench rotamag-magnet-scenario rotamag-plant-sim rotamag-motor-drive
                   rotamag-field-planner)
  rotamag_integration_test(integration_magnet_bench MagnetBench.Ch4ScenarioEndToEnd)
  set_tests_properties(integration_magnet_bench.MagnetBench.Ch4ScenarioEndToEnd PROPERTIES RESOURCE_LOCK stack TIMEOUT 600)
endif()

# Monitoring (issue 11): the `rotamag` CLI's topics / echo / hz against a publisher in the test (types learnt on
# the wire: TypeObject in discovery, TypeLookup for nested types).
add_executable(integration_topic_tools topic_tools_test.cpp)
target_link_libraries(integration_topic_tools PRIVATE rotamag_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(integration_topic_tools PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/monitor)
add_dependencies(integration_topic_tools rotamag)
foreach(t TopicTools.EchoPrintsEveryTypeFieldByField TopicTools.EchoOverUdpOnlyFromAnotherProcess
          TopicTools.EchoAcrossTwoNetworkNamespaces
          TopicTools.EchoOfAnAbsentTopicTimesOutClearly
          TopicTools.HzMeasuresAKnownRate TopicTools.TopicsListsThePublisher)
  rotamag_integration_test(integration_topic_tools ${t})
endforeach()

# Fault matrix (issue 12, docs/reliability.md): one service SIGKILLed in a paced closed loop, time to safe,
# restart, defined state. Paced stacks with bounds on mechanisms, not on wall-clock precision; they take turns
# with the other stacks. The full matrix is DISABLED_AllServices (a bench).
if(TARGET rotamag-localization)
  add_executable(integration_fault_matrix fault_matrix_test.cpp)
  target_link_libraries(integration_fault_matrix PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_fault_matrix rotamag-plant-sim rotamag-coil-drive rotamag-field-planner
                   rotamag-localization)
  foreach(t FaultMatrix.PlannerKilledDuringHover FaultMatrix.DriveKilledDuringHover)
    rotamag_integration_test(integration_fault_matrix ${t})
    set_tests_properties(integration_fault_matrix.${t} PROPERTIES RESOURCE_LOCK stack)
  endforeach()
endif()

# Fault matrix, the magnet rows (issue 12, docs/reliability.md): the paced magnet rig (plant, motor drive, planner
# --realtime), the planner or the motor drive SIGKILLed while the magnet rolls the sphere; time to safe from the
# samples' stamps, restart, defined state. ~15 s each; they take turns with the other stacks.
if(TARGET rotamag-motor-drive)
  add_executable(integration_magnet_faults magnet_faults_test.cpp)
  target_link_libraries(integration_magnet_faults PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_magnet_faults rotamag-plant-sim rotamag-motor-drive rotamag-field-planner)
  foreach(t MagnetFaults.PlannerKilledDuringRollDriveSpinsUpAndRetracts
            MagnetFaults.DriveKilledDuringRollMagnetSpinsOnToTheRetractPoint)
    rotamag_integration_test(integration_magnet_faults ${t})
    set_tests_properties(integration_magnet_faults.${t} PROPERTIES RESOURCE_LOCK stack)
  endforeach()
endif()

# Hot-standby field planner (issue 12, docs/reliability.md "Hot standby"): paced, takes turns with the stacks.
if(TARGET rotamag-localization)
  add_executable(integration_hot_standby hot_standby_test.cpp)
  target_link_libraries(integration_hot_standby PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_hot_standby rotamag-plant-sim rotamag-coil-drive rotamag-field-planner
                   rotamag-localization)
  rotamag_integration_test(integration_hot_standby HotStandby.StandbyTakesOverAndARestartedPrimaryRejoinsAsJunior)
  set_tests_properties(integration_hot_standby.HotStandby.StandbyTakesOverAndARestartedPrimaryRejoinsAsJunior
                       PROPERTIES RESOURCE_LOCK stack)
endif()

# Storm (issue 12 "Bad input", docs/reliability.md "Storm"): invalid and stale samples on every command and setpoint
# topic at 10 kHz bursts during a paced closed-loop hover; ~15 s of storm (ROTAMAG_STORM_SECONDS), ~40 s in all.
# Paced: it takes turns with the other stacks.
if(TARGET rotamag-localization)
  add_executable(integration_storm storm_test.cpp)
  target_link_libraries(integration_storm PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_storm rotamag-plant-sim rotamag-coil-drive rotamag-field-planner rotamag-localization)
  rotamag_integration_test(integration_storm Storm.HoverHoldsAndEveryRejectionIsCounted)
  set_tests_properties(integration_storm.Storm.HoverHoldsAndEveryRejectionIsCounted PROPERTIES RESOURCE_LOCK stack)
endif()

# Soak (issue 12, docs/reliability.md "Soak"): the paced closed-loop hover for ROTAMAG_SOAK_SECONDS (default 180 in
# the suite; 300 = the issue's 5 min; the hour is tests/benchmarks/bench_soak): each service's RSS, fds, threads and
# mapped shm flat, every service alive, no setpoint missing. Deadlines, watchdog counters and the hover are
# reported, not judged, in the suite (beside the other tests on two shared cores they fail on the machine, not the
# stack: measured, docs/reliability.md "Soak"). Takes turns with the other paced stacks.
if(TARGET rotamag-localization)
  add_executable(integration_soak soak_test.cpp)
  target_link_libraries(integration_soak PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_soak rotamag-plant-sim rotamag-coil-drive rotamag-field-planner rotamag-localization)
  rotamag_integration_test(integration_soak Soak.ResourcesFlatAndNoSetpointLost)
  set_tests_properties(integration_soak.Soak.ResourcesFlatAndNoSetpointLost PROPERTIES
                       RESOURCE_LOCK stack TIMEOUT 600 COST 1000)
endif()

# DDS-Security (issue 11, docs/security.md): intruders judged at the plant and the drive, roles, the closed loop under
# the secure profile. Certificates are made at test time by deploy/security/make_lab_ca.sh.
if(TARGET rotamag-localization)
  add_executable(integration_security security_test.cpp)
  target_link_libraries(integration_security PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_security rotamag-plant-sim rotamag-coil-drive rotamag-field-planner rotamag-localization)
  foreach(t Security.PlantAcceptsNoCoilCommandsFromIntruders Security.DriveAcceptsNoSetpointsFromIntruders
            Security.RolesBoundWhatAnIdentityMayWrite Security.ClosedLoopHoverHoldsUnderTheSecureProfile)
    rotamag_integration_test(integration_security ${t})
  endforeach()
  set_tests_properties(integration_security.Security.ClosedLoopHoverHoldsUnderTheSecureProfile PROPERTIES
                       RESOURCE_LOCK stack)
endif()

# Recording and replay (issue 11, docs/recording.md): rotamag record -> an independent MCAP reader (node,
# tests/mcap_reader, installed by the fixture below from the npm registry) -> export -> replay; replayed frames
# into a second localization, replayed poses into a second planner. Each test also uses the domain after its own
# (replay's default, ROTAMAG_DOMAIN_ID + 1), so the counter skips it.
set(ROTAMAG_MCAP_READER_DIR ${CMAKE_BINARY_DIR}/mcap_reader)
foreach(f package.json package-lock.json check_recording.mjs)
  configure_file(${PROJECT_SOURCE_DIR}/tests/mcap_reader/${f} ${ROTAMAG_MCAP_READER_DIR}/${f} COPYONLY)
endforeach()
add_test(NAME mcap_reader_npm_ci COMMAND npm ci --no-audit --no-fund WORKING_DIRECTORY ${ROTAMAG_MCAP_READER_DIR})
set_tests_properties(mcap_reader_npm_ci PROPERTIES FIXTURES_SETUP mcap_reader TIMEOUT 300)
if(TARGET rotamag-localization)
  add_executable(integration_record_replay record_replay_test.cpp)
  target_link_libraries(integration_record_replay PRIVATE rotamag_test_support rotamag_record GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(integration_record_replay PRIVATE ROTAMAG_MCAP_READER_DIR="${ROTAMAG_MCAP_READER_DIR}")
  add_dependencies(integration_record_replay rotamag rotamag-plant-sim rotamag-coil-drive rotamag-field-planner
                   rotamag-localization)
  foreach(t RecordReplay.RoundTripThroughAnIndependentReaderAndReplay RecordReplay.ReplayedFramesReproduceTheLocalizedPoses
            RecordReplay.ReplayedPosesReproduceThePlannerSetpoints)
    rotamag_integration_test(integration_record_replay ${t})
    math(EXPR ROTAMAG_INTEGRATION_DOMAIN "${ROTAMAG_INTEGRATION_DOMAIN} + 1")  # the replay's domain
  endforeach()
  # Its frames are best-effort and every one is expected, its replay pace is judged: not beside a CPU-bound stack.
  set_tests_properties(integration_record_replay.RecordReplay.RoundTripThroughAnIndependentReaderAndReplay PROPERTIES
                       FIXTURES_REQUIRED mcap_reader RESOURCE_LOCK stack)
  set_tests_properties(integration_record_replay.RecordReplay.ReplayedFramesReproduceTheLocalizedPoses
                       integration_record_replay.RecordReplay.ReplayedPosesReproduceThePlannerSetpoints PROPERTIES
                       RESOURCE_LOCK stack)
endif()
# A replayed topic announces the recorded type: echo and a second recorder on the replay domain (the next one).
add_executable(integration_replay_types replay_types_test.cpp)
target_link_libraries(integration_replay_types PRIVATE rotamag_test_support rotamag_record GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(integration_replay_types PRIVATE ROTAMAG_MCAP_READER_DIR="${ROTAMAG_MCAP_READER_DIR}")
add_dependencies(integration_replay_types rotamag)
rotamag_integration_test(integration_replay_types ReplayTypes.EchoAndASecondRecordSeeTheRecordedTypes)
math(EXPR ROTAMAG_INTEGRATION_DOMAIN "${ROTAMAG_INTEGRATION_DOMAIN} + 1")  # the replay's domain
set_tests_properties(integration_replay_types.ReplayTypes.EchoAndASecondRecordSeeTheRecordedTypes PROPERTIES
                     FIXTURES_REQUIRED mcap_reader RESOURCE_LOCK stack)

# Operator at the rig (issue 11): command acknowledgements from the planner and both drives, and teleop from a
# recorded gamepad stream. The coil stacks take turns with the other stacks (RESOURCE_LOCK stack).
if(TARGET rotamag-motor-drive)
  add_executable(integration_operator_ack operator_ack_test.cpp)
  target_link_libraries(integration_operator_ack PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_operator_ack rotamag rotamag-plant-sim rotamag-coil-drive rotamag-field-planner
                   rotamag-motor-drive)
  foreach(t OperatorAck.VelocityRejectedAboveMaxSpeedAcceptedBelow OperatorAck.GoalPathAndCancelAnsweredByThePlanner
            OperatorAck.StopAndEnableAnsweredByTheCoilDrive OperatorAck.MotorDriveAndMagnetPlannerAnswer
            OperatorAck.TeleopMovesTheSwimmerAndReleaseOrKillStopsIt)
    rotamag_integration_test(integration_operator_ack ${t})
    set_tests_properties(integration_operator_ack.${t} PROPERTIES RESOURCE_LOCK stack)
  endforeach()
endif()

# Multi-host (issue 11 "Deployment", docs/dds.md "Lab network"): the closed loop over three network namespaces (rig,
# vision, operator) joined by a bridge, lab profile and discovery server; captures prove nothing leaves the subnet
# and tshark finds the run's topics and types. Needs root (skips otherwise) and tshark (deploy/setup.sh).
# The stock `fastdds discovery` server needs rotamag's TypeObjects registered (support/typeobject_preload.cpp).
add_library(rotamag_typeobject_preload SHARED support/typeobject_preload.cpp)
target_link_libraries(rotamag_typeobject_preload PRIVATE rotamag_idl)
set_target_properties(rotamag_typeobject_preload PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
if(TARGET rotamag-localization)
  add_executable(integration_multihost multihost_test.cpp)
  target_compile_definitions(integration_multihost PRIVATE
    ROTAMAG_TYPEOBJECT_PRELOAD="$<TARGET_FILE:rotamag_typeobject_preload>")
  target_link_libraries(integration_multihost PRIVATE rotamag_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
  add_dependencies(integration_multihost rotamag_typeobject_preload rotamag rotamag-plant-sim rotamag-coil-drive rotamag-field-planner
                   rotamag-localization)
  foreach(t MultiHost.LabProfileHoverAcrossThreeHosts MultiHost.DiscoveryServerHoverAcrossThreeHosts)
    rotamag_integration_test(integration_multihost ${t})
    set_tests_properties(integration_multihost.${t} PROPERTIES RESOURCE_LOCK stack TIMEOUT 900)
  endforeach()
endif()

# `rotamag stats` (issue 11 "Monitoring"): Fast DDS statistics of a known 50 Hz publisher.
add_executable(integration_stats stats_test.cpp)
target_link_libraries(integration_stats PRIVATE rotamag_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
add_dependencies(integration_stats rotamag)
foreach(t Stats.ReportsAKnownPublisher Stats.NoStatisticsSaysHowToEnableThem)
  rotamag_integration_test(integration_stats ${t})
endforeach()

# DDS domain ids end at 232 (the RTPS port formula); the unit DDS tests use 200..232.
if(ROTAMAG_INTEGRATION_DOMAIN GREATER 232)
  message(FATAL_ERROR "integration test domains run to ${ROTAMAG_INTEGRATION_DOMAIN} (> 232): lower ROTAMAG_INTEGRATION_DOMAIN_BASE")
endif()
