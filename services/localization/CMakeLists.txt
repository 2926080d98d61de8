# Localization: the vision library rotamag_vision (segmentation, centroid model, stereo estimator, tracker,
# localizer, frame checks and grouping, video input, localization.yaml; OpenCV + Eigen, no DDS) on the common
# camera models (rotamag_camera, common/camera), its DDS message helpers rotamag_vision_dds, and
# rotamag-localization.
file(GLOB_RECURSE ROTAMAG_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/rotamag/*.cpp)
add_library(rotamag_vision STATIC ${ROTAMAG_VISION_SOURCES})
target_include_directories(rotamag_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
# rotamag_config (common/config, through rotamag_camera): the validating YAML reader for localization.yaml.
target_link_libraries(rotamag_vision PUBLIC rotamag_camera rotamag_config Eigen3::Eigen yaml-cpp
  opencv_core opencv_imgproc opencv_calib3d opencv_videoio opencv_video)  # video: cv::KalmanFilter
target_include_directories(rotamag_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Frames -> the localizer's input, poses -> DevicePose; calibrations and frames: rotamag_camera_dds (common).
file(GLOB_RECURSE ROTAMAG_VISION_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapter/rotamag/*.cpp)
add_library(rotamag_vision_dds STATIC ${ROTAMAG_VISION_DDS_SOURCES})
target_include_directories(rotamag_vision_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/adapter)
target_link_libraries(rotamag_vision_dds PUBLIC rotamag_vision rotamag_camera_dds rotamag_dds)

add_executable(rotamag-localization main.cpp)
target_link_libraries(rotamag-localization PRIVATE rotamag_vision_dds spdlog::spdlog CLI11::CLI11)
set_target_properties(rotamag-localization PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# tests/CMakeLists.txt makes unit_vision from tests/unit/vision/ and tests/benchmarks/ makes bench_localization,
# both with a fixed list of libraries; add rotamag_vision to them once those targets exist (end of the top
# level), so no shared CMake file needs to know about this library.
function(rotamag_vision_link_consumers)
  if(TARGET unit_vision)
    target_link_libraries(unit_vision PRIVATE rotamag_vision_dds)
    target_compile_definitions(unit_vision PRIVATE ROTAMAG_VISION_TEST_TMP="${CMAKE_BINARY_DIR}/test_tmp")
  endif()
  if(TARGET bench_localization)
    target_link_libraries(bench_localization PRIVATE rotamag_vision)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL rotamag_vision_link_consumers)
