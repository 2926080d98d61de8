# Plant simulator: the model library (no DDS, no OpenCV; unit-tested in tests/unit/plant), its DDS adapter with the
# simulated cameras (rotamag_plant_dds, on the common camera models and their DDS conversion: rotamag_camera,
# rotamag_camera_dds), and the executable.
file(GLOB_RECURSE ROTAMAG_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/rotamag/*.cpp)
add_library(rotamag_plant STATIC ${ROTAMAG_PLANT_SOURCES})
target_include_directories(rotamag_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(rotamag_plant PUBLIC rotamag_core rotamag_drive_core rotamag_config
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  yaml-cpp spdlog::spdlog Threads::Threads)

add_library(rotamag_plant_dds STATIC plant_dds.cpp camera_publisher.cpp plant_cameras.cpp)
target_include_directories(rotamag_plant_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_plant_dds PUBLIC rotamag_plant rotamag_dds rotamag_camera rotamag_camera_dds)

add_executable(rotamag-plant-sim main.cpp)
target_link_libraries(rotamag-plant-sim PRIVATE rotamag_plant_dds CLI11::CLI11)
set_target_properties(rotamag-plant-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# tests/CMakeLists.txt builds unit_plant from tests/unit/plant/ with a fixed list of libraries; the camera tests
# there also need the adapter. Link it once that target exists (end of the top level).
function(rotamag_plant_link_consumers)
  if(TARGET unit_plant)
    target_link_libraries(unit_plant PRIVATE rotamag_plant_dds)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL rotamag_plant_link_consumers)
add_subdirectory(sensitivity)   # rotamag-sensitivity: seed ch.2 sec.4.4 on the plant model (docs/physics.md)
