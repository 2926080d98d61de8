# Fuzz targets (docs/reliability.md "Fuzzing"): one LLVMFuzzerTestOneInput per <name>_fuzz.cpp, corpus in
# corpus/<name>/.
#   ROTAMAG_FUZZ=ON (clang, its own build dir; tests/fuzz/run_fuzzers.sh): fuzz_<name>, libFuzzer + ASan + UBSan.
#   otherwise (the ordinary build): replay_<name>, the same source with replay_main.cpp, and a ctest
#   fuzz_replay.<name> (label "fuzz") that feeds every corpus file once.
# Each entry: name:KEY[,KEY]; a KEY names the code under test (the libraries below).
set(ROTAMAG_FUZZ_TARGETS
  "coil_setpoint:DRIVE" "magnet_setpoint:MOTOR" "planner_goal:PLANNER" "magnet_task:PLANNER"
  "coils:CONFIG" "device:CAMERA" "calibration:CONFIG" "drive:DRIVE" "motor_drive:MOTOR" "planner:PLANNER"
  "planner_magnet:PLANNER" "plant:PLANT,BENCH" "localization:VISION" "cameras:CAMERA" "compose:BENCH"
  "scenario:BENCH" "magnet_scenario:BENCH" "waypoints:CLI" "magnet_task_file:CLI" "dipole_csv:CLI")

# The ordinary build links the services' libraries. The fuzz build (instrumented, compiled again by clang) links
# the drives' and planner's libraries whole but, of the big ones (bench, CLI, plant, localization, cameras), only
# the reader sources themselves: the same files, without compiling a simulator or a plotter for nothing.
set(FUZZ_LIB_CONFIG rotamag_config)
set(FUZZ_LIB_DRIVE rotamag_drive)
set(FUZZ_LIB_MOTOR rotamag_motor_drive)
set(FUZZ_LIB_PLANNER rotamag_planner)
if(ROTAMAG_FUZZ)
  set(svc ${PROJECT_SOURCE_DIR}/services)
  set(cam ${PROJECT_SOURCE_DIR}/common/camera/rotamag/camera)
  add_library(rotamag_fuzz_camera_readers STATIC ${cam}/camera_rig.cpp ${cam}/camera_model.cpp ${cam}/device_geometry.cpp)
  target_include_directories(rotamag_fuzz_camera_readers PUBLIC ${PROJECT_SOURCE_DIR}/common/camera)
  target_include_directories(rotamag_fuzz_camera_readers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(rotamag_fuzz_camera_readers PUBLIC rotamag_config opencv_core opencv_imgproc opencv_calib3d)
  add_library(rotamag_fuzz_plant_readers STATIC ${svc}/plant_sim/lib/rotamag/plant/plant_config.cpp)
  target_include_directories(rotamag_fuzz_plant_readers PUBLIC ${svc}/plant_sim/lib)
  target_link_libraries(rotamag_fuzz_plant_readers PUBLIC rotamag_config)
  add_library(rotamag_fuzz_vision_readers STATIC ${svc}/localization/lib/rotamag/vision/localization_config.cpp)
  target_include_directories(rotamag_fuzz_vision_readers PUBLIC ${svc}/localization/lib)
  target_link_libraries(rotamag_fuzz_vision_readers PUBLIC rotamag_fuzz_camera_readers)
  add_library(rotamag_fuzz_bench_readers STATIC ${svc}/bench/rotamag/bench/compose.cpp
              ${svc}/bench/rotamag/bench/scenario.cpp ${svc}/bench/rotamag/bench/magnet_scenario.cpp
              ${svc}/bench/rotamag/bench/magnet_plant_info.cpp ${svc}/bench/rotamag/bench/expand.cpp)
  target_include_directories(rotamag_fuzz_bench_readers PUBLIC ${svc}/bench)
  target_link_libraries(rotamag_fuzz_bench_readers PUBLIC rotamag_config)
  target_compile_definitions(rotamag_fuzz_bench_readers PUBLIC ROTAMAG_BENCH_SOURCE_DIR="${ROTAMAG_SOURCE_DIR}")
  add_library(rotamag_fuzz_cli_readers STATIC ${svc}/cli/waypoints_file.cpp ${svc}/cli/magnet_task_file.cpp
              ${svc}/cli/dipole_calibration.cpp)
  target_include_directories(rotamag_fuzz_cli_readers PUBLIC ${svc}/cli)
  target_link_libraries(rotamag_fuzz_cli_readers PUBLIC rotamag_config)
  set(FUZZ_LIB_CAMERA rotamag_fuzz_camera_readers)
  set(FUZZ_LIB_PLANT rotamag_fuzz_plant_readers)
  set(FUZZ_LIB_VISION rotamag_fuzz_vision_readers)
  set(FUZZ_LIB_BENCH rotamag_fuzz_bench_readers)
  set(FUZZ_LIB_CLI rotamag_fuzz_cli_readers)
else()
  set(FUZZ_LIB_CAMERA rotamag_camera)
  set(FUZZ_LIB_PLANT rotamag_plant)
  set(FUZZ_LIB_VISION rotamag_vision)
  set(FUZZ_LIB_BENCH rotamag_bench_lib)
  set(FUZZ_LIB_CLI rotamag_cli_lib)
endif()

add_library(rotamag_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(rotamag_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_fuzz_support PUBLIC rotamag_config)

set(fuzz_names "")
foreach(entry ${ROTAMAG_FUZZ_TARGETS})
  string(REGEX REPLACE "[:,]" ";" parts "${entry}")
  list(GET parts 0 name)
  list(SUBLIST parts 1 -1 keys)
  set(libs "")
  foreach(key ${keys})
    list(APPEND libs ${FUZZ_LIB_${key}})
  endforeach()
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
