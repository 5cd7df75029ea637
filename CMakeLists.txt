# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(sheardem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard (17 or 20; Kokkos 5 needs 20)")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

include(FeatureSummary)
option(SHEARDEM_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SHEARDEM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SHEARDEM_REQUIRE_ALL "Require every optional dependency (CI)" OFF)
set(SHEARDEM_BACKENDS "Serial;OpenMP" CACHE STRING
    "Host backends the tests are compiled for (subset of Serial;OpenMP; CUDA builds add Cuda)")
set(SHEARDEM_TEST_THREADS 2 CACHE STRING "Threads for OpenMP tests")

# ---- Kokkos: a user's install (Kokkos_ROOT) or the bootstrap of scripts/setup --------------
find_package(Kokkos 3.4 CONFIG REQUIRED)
message(STATUS "Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}; devices: ${Kokkos_DEVICES}")

include(SheardemDependencies)
include(SheardemWarnings)

configure_file(cmake/sheardem_config.hpp.in ${PROJECT_BINARY_DIR}/generated/sheardem/config.hpp @ONLY)

add_subdirectory(src)
include(CTest)
if(BUILD_TESTING AND SHEARDEM_ENABLE_GTEST)
  add_subdirectory(tests)
endif()
if(SHEARDEM_ENABLE_BENCHMARK AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

feature_summary(WHAT ALL INCLUDE_QUIET_PACKAGES FATAL_ON_MISSING_REQUIRED_PACKAGES)
