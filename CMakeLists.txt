cmake_minimum_required(VERSION 3.25)
project(legd VERSION 0.1.0 LANGUAGES CXX)

# Release unless the caller chose otherwise: the daemon runs per scan, and the
# benchmarks and timing-sensitive integration tests assume optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LEGD_WERROR "Treat warnings in project code as errors (the test configuration)" OFF)
option(LEGD_BUILD_TESTS "Build the test suite" ON)
set(LEGD_SANITIZE "" CACHE STRING "Comma-separated sanitizers for the whole build, e.g. address,undefined or thread")
if(LEGD_SANITIZE)
  # Everything, tests included, so a bug in any layer is caught; failures abort.
  # GCC 12 reports false maybe-uninitialized warnings in instrumented
  # standard-library code; they would stop the -Werror build. -g1 (line
  # tables) is all a sanitizer report needs for file:line frames; full -g made
  # the ASan tree 5.6 GB, and a CI machine ran out of disk linking it.
  add_compile_options(-fsanitize=${LEGD_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g1
    -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=${LEGD_SANITIZE})
endif()

# An instruction set beyond the portable x86-64 baseline, for a robot whose
# CPU has it, e.g. x86-64-v3 (AVX2 and FMA). Empty (the default, and the
# container image): portable. Such a build fuses multiplies and adds, so its
# scores differ from the portable build's in the last digits and
# pipeline_golden_test, which holds the portable build's, is not for it.
set(LEGD_MARCH "" CACHE STRING "Target instruction set (-march=), e.g. x86-64-v3; empty: portable")
if(LEGD_MARCH)
  add_compile_options(-march=${LEGD_MARCH})
endif()

find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(CURL REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(civetweb CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_program(GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)

include(cmake/legd_warnings.cmake)
include(cmake/legd_version.cmake)
include(cmake/legd_rosbag.cmake)

add_subdirectory(third_party)
add_subdirectory(base)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(client)
add_subdirectory(tools)
add_subdirectory(bench)

if(LEGD_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
