# Operator CLI `rotamag`. DDS-free pieces live in rotamag_cli_lib (unit-tested).
add_library(rotamag_cli_lib STATIC solve_commands.cpp calibrate_swimmer.cpp axis_response.cpp model_calibration.cpp waypoints_file.cpp
            json_fields.cpp magnet_solve.cpp dipole_calibration.cpp magnet_task_file.cpp
            stepout_solve.cpp topic_rate.cpp yaml_from_json.cpp export_csv.cpp ack_collector.cpp stats_samples.cpp)
target_include_directories(rotamag_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_cli_lib PUBLIC rotamag_core rotamag_config nlohmann_json::nlohmann_json yaml-cpp)

# Teleop (issue 11): gamepad -> velocity commands through libevdev; DDS-free, unit-tested on recorded streams.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEVDEV REQUIRED IMPORTED_TARGET libevdev)
add_library(rotamag_teleop_lib STATIC teleop_event_names.cpp teleop_config.cpp teleop_mapper.cpp teleop_controller.cpp
            teleop_loop.cpp teleop_replay.cpp teleop_evdev.cpp)
target_include_directories(rotamag_teleop_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_teleop_lib PUBLIC rotamag_core rotamag_config yaml-cpp PkgConfig::LIBEVDEV)

add_executable(rotamag main.cpp teleop_command.cpp dds_experiment.cpp monitor_commands.cpp dds_introspect.cpp
               raw_sample_type.cpp raw_topic_reader.cpp topic_echo.cpp topic_hz.cpp topic_list.cpp stats_command.cpp
               record_commands.cpp record_command.cpp record_types.cpp replay_command.cpp replay_rules.cpp replay_types.cpp export_command.cpp)
target_link_libraries(rotamag PRIVATE rotamag_cli_lib rotamag_teleop_lib rotamag_dds rotamag_camera rotamag_record
                      CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(rotamag PRIVATE ROTAMAG_VERSION="${PROJECT_VERSION}")
set_target_properties(rotamag PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
