cmake_minimum_required(VERSION 3.20)
project(rotamag VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ROTAMAG_BUILD_TESTS "Build unit and integration tests" ON)
option(ROTAMAG_BUILD_BENCHMARKS "Build benchmarks" ON)
# libFuzzer build (clang, its own build dir: tests/fuzz/run_fuzzers.sh): everything instrumented for coverage and
# ASan + UBSan (a UB report aborts), tests/fuzz builds the fuzz_* targets instead of the corpus replays.
option(ROTAMAG_FUZZ "libFuzzer + ASan + UBSan build of tests/fuzz (clang)" OFF)
if(ROTAMAG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROTAMAG_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra)

# Where services find deploy/ files (profiles, default configs) when run from the build tree.
set(ROTAMAG_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)

if(ROTAMAG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
