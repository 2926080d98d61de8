# Bench: the launcher (rotamag-bench) that starts a whole topology from a compose-style file, and the ch.2
# scenario runner (rotamag-scenario) that flies the seed's manoeuvres and writes the table and the picture, and the
# magnet rig's scenario runner (rotamag-magnet-scenario, seed ch.4-5).
# rotamag_bench_lib holds everything that needs no DDS (parsing, supervision, metrics, plotting) so it is
# unit-tested in tests/unit/bench.
file(GLOB BENCH_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rotamag/bench/*.cpp)
add_library(rotamag_bench_lib STATIC ${BENCH_LIB_SOURCES})
target_include_directories(rotamag_bench_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_bench_lib PUBLIC rotamag_core rotamag_config yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
                                              opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(rotamag_bench_lib PUBLIC ROTAMAG_BENCH_SOURCE_DIR="${ROTAMAG_SOURCE_DIR}")

add_executable(rotamag-bench launcher_main.cpp health_probe.cpp)
target_link_libraries(rotamag-bench PRIVATE rotamag_bench_lib rotamag_dds CLI11::CLI11 spdlog::spdlog)

add_executable(rotamag-scenario scenario_main.cpp scenario_dds.cpp)
target_link_libraries(rotamag-scenario PRIVATE rotamag_bench_lib rotamag_dds CLI11::CLI11 spdlog::spdlog)

# The magnet rig's scenario job (deploy/scenarios/ch4.yaml, deploy/bench_magnet.compose.yaml).
add_executable(rotamag-magnet-scenario magnet_scenario_main.cpp magnet_scenario_dds.cpp)
target_link_libraries(rotamag-magnet-scenario PRIVATE rotamag_bench_lib rotamag_dds CLI11::CLI11 spdlog::spdlog)

set_target_properties(rotamag-bench rotamag-scenario rotamag-magnet-scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
