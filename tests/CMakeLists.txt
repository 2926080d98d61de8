include(GoogleTest)

# Unit tests: each folder tests/unit/<area>/ becomes one executable unit_<area>; every test case is its own
# ctest entry (label "unit"), so ctest -j runs them in parallel.
set(ROTAMAG_TEST_LIBS rotamag_core rotamag_config GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
foreach(lib rotamag_dds rotamag_plant rotamag_drive_core rotamag_drive rotamag_motor_drive rotamag_planner rotamag_cli_lib rotamag_teleop_lib rotamag_bench_lib rotamag_vision
            rotamag_sensitivity rotamag_record)
  if(TARGET ${lib})
    list(APPEND ROTAMAG_TEST_LIBS ${lib})
  endif()
endforeach()
file(GLOB ROTAMAG_UNIT_AREAS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(area_dir ${ROTAMAG_UNIT_AREAS})
  if(IS_DIRECTORY ${area_dir})
    get_filename_component(area ${area_dir} NAME)
    file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/*.cpp)
    if(area_sources)
      add_executable(unit_${area} ${area_sources})
      target_link_libraries(unit_${area} PRIVATE ${ROTAMAG_TEST_LIBS})
      gtest_discover_tests(unit_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
    endif()
  endif()
endforeach()

# unit_magnet also runs the `rotamag` CLI as a process and loads deploy/config files (test_magnet_solve_json.cpp,
# test_dipole_calibration.cpp).
if(TARGET unit_magnet AND TARGET rotamag)
  add_dependencies(unit_magnet rotamag)
  target_compile_definitions(unit_magnet PRIVATE ROTAMAG_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                 ROTAMAG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Architecture checks (cmake -P scripts, nothing to build): tests/architecture/.
add_subdirectory(architecture)

# Fuzz targets and their corpus replays (label "fuzz"): tests/fuzz/CMakeLists.txt.
add_subdirectory(fuzz)

# Integration tests (multi-process over DDS): tests/integration/CMakeLists.txt.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

if(ROTAMAG_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
