# Multi-process integration tests: real service executables on a per-test DDS domain.
add_library(rotamag_test_support STATIC support/service_process.cpp support/bench_stack.cpp)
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

# One ctest entry per test case, each on its own DDS domain (150 + index), so they can run in parallel.
set(ROTAMAG_INTEGRATION_DOMAIN 150)
function(rotamag_integration_test exe name)
  math(EXPR dom "${ROTAMAG_INTEGRATION_DOMAIN} + 1")
  set(ROTAMAG_INTEGRATION_DOMAIN ${dom} PARENT_SCOPE)
  add_test(NAME ${exe}.${name} COMMAND ${exe} --gtest_filter=${name})
  set_tests_properties(${exe}.${name} PROPERTIES ENVIRONMENT "ROTAMAG_DOMAIN_ID=${dom}" LABELS integration TIMEOUT 300)
endfunction()

foreach(t HelmholtzBench.HorizontalVelocityMatchesCommand HelmholtzBench.HoverHoldsAltitude
          HelmholtzBench.ThirtyDegreesDownGoesDown HelmholtzBench.PlannerKilledDriveRampsToZero
          HelmholtzBench.BadSetpointRejected)
  rotamag_integration_test(integration_helmholtz ${t})
endforeach()

# Closed loop over cameras and localization (needs rotamag-localization).
if(TARGET rotamag-localization)
  add_executable(integration_closed_loop closed_loop_test.cpp)
  target_link_libraries(integration_closed_loop PRIVATE rotamag_test_support GTest::gtest_main)
  add_dependencies(integration_closed_loop rotamag-plant-sim rotamag-coil-drive rotamag-field-planner rotamag-localization)
  foreach(t ClosedLoop.LocalizationMatchesGroundTruth ClosedLoop.ViscosityFifteenPercentHigh ClosedLoop.ViscosityFifteenPercentLow ClosedLoop.LocalizationLostStopsMotion
            ClosedLoop.GoalWithoutHoldStopsOnArrival)
    rotamag_integration_test(integration_closed_loop ${t})
  endforeach()
endif()

# Process hygiene of the test support: data-sharing files of SIGKILLed services, services dying with the test.
add_executable(integration_process_hygiene process_hygiene_test.cpp)
target_link_libraries(integration_process_hygiene PRIVATE rotamag_test_support GTest::gtest_main)
add_dependencies(integration_process_hygiene rotamag-plant-sim rotamag-coil-drive)
foreach(t ProcessHygiene.OnlyUnusedFilesOfTheKilledProcessAreRemoved ProcessHygiene.KilledServiceDataSharingFilesRemoved
          ProcessHygiene.ServiceDiesWithKilledTestProcess)
  rotamag_integration_test(integration_process_hygiene ${t})
endforeach()

# Tests that judge the physics of a paced, real-time stack (hover drift, velocity, tracking within tens of µm)
# take turns: three such stacks (plant + 1 kHz drive + planner, with camera rendering and localization for the
# closed loop) on two cores starve each other's loops (a late drive tick is a field error the swimmer feels),
# which measures the machine, not the code. Short and timing-tolerant tests still run beside them.
set(ROTAMAG_PACED_TESTS integration_helmholtz.HelmholtzBench.HorizontalVelocityMatchesCommand
    integration_helmholtz.HelmholtzBench.HoverHoldsAltitude integration_helmholtz.HelmholtzBench.ThirtyDegreesDownGoesDown)
if(TARGET rotamag-localization)
  list(APPEND ROTAMAG_PACED_TESTS integration_closed_loop.ClosedLoop.LocalizationMatchesGroundTruth
       integration_closed_loop.ClosedLoop.ViscosityFifteenPercentHigh integration_closed_loop.ClosedLoop.ViscosityFifteenPercentLow
       integration_closed_loop.ClosedLoop.GoalWithoutHoldStopsOnArrival integration_closed_loop.ClosedLoop.LocalizationLostStopsMotion)
endif()
# A high COST starts this serial chain first (it is the suite's critical path).
set_tests_properties(${ROTAMAG_PACED_TESTS} PROPERTIES RESOURCE_LOCK paced_stack COST 1000)
