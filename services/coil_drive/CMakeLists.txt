# Coil-current drive: DDS-free library rotamag_drive (the coil allocator and ports on the shared drive core
# rotamag_drive_core, config; unit-tested) and the executable rotamag-coil-drive (loop, DDS adapter,
# SimCoilPort).
file(GLOB ROTAMAG_DRIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/rotamag/drive/*.cpp)

# comedilib analog output (the seed's Sensoray 626 path): only when libcomedi is available.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(COMEDILIB QUIET IMPORTED_TARGET comedilib)
endif()
if(COMEDILIB_FOUND)
  set(ROTAMAG_COMEDI_TARGET PkgConfig::COMEDILIB)
else()
  find_library(COMEDI_LIBRARY comedi)
  find_path(COMEDI_INCLUDE_DIR comedilib.h)
  if(COMEDI_LIBRARY AND COMEDI_INCLUDE_DIR)
    add_library(rotamag_comedi_imported UNKNOWN IMPORTED)
    set_target_properties(rotamag_comedi_imported PROPERTIES IMPORTED_LOCATION ${COMEDI_LIBRARY}
                          INTERFACE_INCLUDE_DIRECTORIES ${COMEDI_INCLUDE_DIR})
    set(ROTAMAG_COMEDI_TARGET rotamag_comedi_imported)
  endif()
endif()
if(NOT ROTAMAG_COMEDI_TARGET)
  list(FILTER ROTAMAG_DRIVE_SOURCES EXCLUDE REGEX "comedi_coil_port\\.cpp$")
  message(STATUS "coil_drive: libcomedi not found, the comedi port is not built")
endif()

add_library(rotamag_drive STATIC ${ROTAMAG_DRIVE_SOURCES})
target_include_directories(rotamag_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(rotamag_drive PUBLIC rotamag_drive_core rotamag_core rotamag_config yaml-cpp)
if(ROTAMAG_COMEDI_TARGET)
  target_link_libraries(rotamag_drive PUBLIC ${ROTAMAG_COMEDI_TARGET})
  target_compile_definitions(rotamag_drive PUBLIC ROTAMAG_HAVE_COMEDI=1)
endif()

add_executable(rotamag-coil-drive main.cpp dds_adapter.cpp)
target_link_libraries(rotamag-coil-drive PRIVATE rotamag_drive rotamag_dds CLI11::CLI11 spdlog::spdlog Threads::Threads)
set_target_properties(rotamag-coil-drive PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS rotamag-coil-drive RUNTIME DESTINATION bin)
