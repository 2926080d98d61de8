# Actuator-motor drive: DDS-free library rotamag_motor_drive (the motor allocator and ports on the shared drive
# core rotamag_drive_core, config; unit-tested) and the executable rotamag-motor-drive (loop, DDS adapter,
# SimMotorPort). docs/drive.md "Motor drive".
file(GLOB ROTAMAG_MOTOR_DRIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/rotamag/motor_drive/*.cpp)
add_library(rotamag_motor_drive STATIC ${ROTAMAG_MOTOR_DRIVE_SOURCES})
target_include_directories(rotamag_motor_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(rotamag_motor_drive PUBLIC rotamag_drive_core rotamag_core rotamag_config yaml-cpp)

add_executable(rotamag-motor-drive main.cpp dds_adapter.cpp)
target_link_libraries(rotamag-motor-drive PRIVATE rotamag_motor_drive rotamag_dds CLI11::CLI11 spdlog::spdlog Threads::Threads)
set_target_properties(rotamag-motor-drive PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS rotamag-motor-drive RUNTIME DESTINATION bin)
