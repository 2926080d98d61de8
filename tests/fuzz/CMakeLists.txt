# Fuzz targets (docs/reliability.md "Fuzzing"): one LLVMFuzzerTestOneInput per <name>_fuzz.cpp, corpus in
# corpus/<name>/.
#   ROTAMAG_FUZZ=ON (clang, its own build dir; tests/fuzz/run_fuzzers.sh): fuzz_<name>, libFuzzer + ASan + UBSan.
#   otherwise (the ordinary build): replay_<name>, the same source with replay_main.cpp, and a ctest
#   fuzz_replay.<name> (label "fuzz") that feeds every corpus file once.
set(ROTAMAG_FUZZ_TARGETS
  # name             libraries it needs (only these are built in the fuzz build)
  "coil_setpoint:rotamag_drive"
  "magnet_setpoint:rotamag_motor_drive"
  "planner_goal:rotamag_planner"
  "magnet_task:rotamag_planner"
  "coils:rotamag_config"
  "device:rotamag_camera"
  "calibration:rotamag_config"
  "drive:rotamag_drive"
  "motor_drive:rotamag_motor_drive"
  "planner:rotamag_planner"
  "planner_magnet:rotamag_planner"
  "plant:rotamag_plant,rotamag_bench_lib"
  "localization:rotamag_vision"
  "cameras:rotamag_camera"
  "compose:rotamag_bench_lib"
  "scenario:rotamag_bench_lib"
  "magnet_scenario:rotamag_bench_lib"
  "waypoints:rotamag_cli_lib"
  "magnet_task_file:rotamag_cli_lib"
  "dipole_csv:rotamag_cli_lib")

add_library(rotamag_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(rotamag_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_fuzz_support PUBLIC rotamag_config)

set(fuzz_names "")
foreach(entry ${ROTAMAG_FUZZ_TARGETS})
  string(REGEX REPLACE "[:,]" ";" parts "${entry}")
  list(GET parts 0 name)
  list(SUBLIST parts 1 -1 libs)
  list(APPEND fuzz_names ${name})
  if(ROTAMAG_FUZZ)
    add_executable(fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(fuzz_${name} PRIVATE rotamag_fuzz_support ${libs})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  else()
    add_executable(replay_${name} ${name}_fuzz.cpp replay_main.cpp)
    target_link_libraries(replay_${name} PRIVATE rotamag_fuzz_support ${libs})
    add_test(NAME fuzz_replay.${name} COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "fuzz" TIMEOUT 120)
  endif()
endforeach()
if(ROTAMAG_FUZZ)
  add_custom_target(fuzz_all)
  foreach(name ${fuzz_names})
    add_dependencies(fuzz_all fuzz_${name})
  endforeach()
else()
  add_custom_target(replay_all)
  foreach(name ${fuzz_names})
    add_dependencies(replay_all replay_${name})
  endforeach()
endif()
