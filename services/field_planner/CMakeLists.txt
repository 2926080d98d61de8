# Field planner: seed ch.2 velocity control (and, later, closed loop) -> rotating-field setpoints.
file(GLOB PLANNER_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/rotamag/planner/*.cpp)
add_library(rotamag_planner STATIC ${PLANNER_LIB_SOURCES})
target_include_directories(rotamag_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(rotamag_planner PUBLIC rotamag_core rotamag_config yaml-cpp)

add_executable(rotamag-field-planner main.cpp magnet_adapter.cpp)
target_link_libraries(rotamag-field-planner PRIVATE rotamag_planner rotamag_dds CLI11::CLI11 spdlog::spdlog)
set_target_properties(rotamag-field-planner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
