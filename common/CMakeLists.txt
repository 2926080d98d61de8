# Pure core: physics, device models, control algorithms, limits. Eigen only: no DDS, no I/O.
file(GLOB_RECURSE ROTAMAG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/rotamag/*.cpp)
add_library(rotamag_core STATIC ${ROTAMAG_CORE_SOURCES})
target_include_directories(rotamag_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(rotamag_core PUBLIC Eigen3::Eigen)

# Configuration files (YAML) -> core models, validated on load. I/O, but still no DDS.
file(GLOB_RECURSE ROTAMAG_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/rotamag/*.cpp)
if(ROTAMAG_CONFIG_SOURCES)
  add_library(rotamag_config STATIC ${ROTAMAG_CONFIG_SOURCES})
  set(scope PUBLIC)
else()
  add_library(rotamag_config INTERFACE)
  set(scope INTERFACE)
endif()
target_include_directories(rotamag_config ${scope} ${CMAKE_CURRENT_SOURCE_DIR}/config)
target_link_libraries(rotamag_config ${scope} rotamag_core yaml-cpp)
target_compile_definitions(rotamag_config ${scope} ROTAMAG_SOURCE_DIR="${ROTAMAG_SOURCE_DIR}")

# The drive core shared by the coil-current and actuator-motor drives (modes, watchdog, validation frame,
# events, loop timing, shutdown ramp; the Allocator and Port seams). No DDS, no YAML.
file(GLOB_RECURSE ROTAMAG_DRIVE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/drive/rotamag/*.cpp)
add_library(rotamag_drive_core STATIC ${ROTAMAG_DRIVE_CORE_SOURCES})
target_include_directories(rotamag_drive_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/drive)
target_link_libraries(rotamag_drive_core PUBLIC rotamag_core)

# The thin DDS layer.
file(GLOB_RECURSE ROTAMAG_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds/rotamag/*.cpp)
if(ROTAMAG_DDS_SOURCES)
  add_library(rotamag_dds STATIC ${ROTAMAG_DDS_SOURCES})
  set(scope PUBLIC)
else()
  add_library(rotamag_dds INTERFACE)
  set(scope INTERFACE)
endif()
target_include_directories(rotamag_dds ${scope} ${CMAKE_CURRENT_SOURCE_DIR}/dds)
target_link_libraries(rotamag_dds ${scope} rotamag_core rotamag_idl fastrtps fastcdr spdlog::spdlog Threads::Threads)
target_compile_definitions(rotamag_dds ${scope} ROTAMAG_SOURCE_DIR="${ROTAMAG_SOURCE_DIR}")

# Camera models shared by the plant's simulated cameras and the localization (camera model, rig and calibration
# files, checkerboard calibration, device geometry, silhouette renderer). OpenCV + Eigen, no DDS.
file(GLOB_RECURSE ROTAMAG_CAMERA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/camera/rotamag/*.cpp)
add_library(rotamag_camera STATIC ${ROTAMAG_CAMERA_SOURCES})
target_include_directories(rotamag_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/camera)
target_include_directories(rotamag_camera SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(rotamag_camera PUBLIC rotamag_config Eigen3::Eigen
  opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs)

# Camera calibrations and frames <-> the DDS contract (idl/camera.idl), for the plant and the localization.
file(GLOB_RECURSE ROTAMAG_CAMERA_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/camera_dds/rotamag/*.cpp)
add_library(rotamag_camera_dds STATIC ${ROTAMAG_CAMERA_DDS_SOURCES})
target_include_directories(rotamag_camera_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/camera_dds)
target_link_libraries(rotamag_camera_dds PUBLIC rotamag_camera rotamag_dds)

# Recording (issue 11, docs/recording.md): a small MCAP writer/reader and the project's IDL embedded as omgidl
# schema text. No DDS (the recorder and replay in services/cli feed it).
find_package(ZLIB REQUIRED)
file(GLOB ROTAMAG_IDL_TEXTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
set(ROTAMAG_IDL_EMBED ${CMAKE_CURRENT_BINARY_DIR}/record_gen/idl_texts.cpp)
add_custom_command(OUTPUT ${ROTAMAG_IDL_EMBED}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${PROJECT_SOURCE_DIR}/idl -DOUT=${ROTAMAG_IDL_EMBED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/record/embed_idl.cmake
  DEPENDS ${ROTAMAG_IDL_TEXTS} ${CMAKE_CURRENT_SOURCE_DIR}/record/embed_idl.cmake
  COMMENT "embedding idl/*.idl for recordings" VERBATIM)
file(GLOB_RECURSE ROTAMAG_RECORD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/record/rotamag/*.cpp)
add_library(rotamag_record STATIC ${ROTAMAG_RECORD_SOURCES} ${ROTAMAG_IDL_EMBED})
target_include_directories(rotamag_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/record)
target_link_libraries(rotamag_record PUBLIC ZLIB::ZLIB)
