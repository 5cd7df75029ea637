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
# A CUDA Kokkos links the shared CUDA runtime (CUDA::cudart); a binary that must run on a node
# without the toolkit (scripts/gpu-pack) takes the static one instead: only the driver,
# libcuda.so.1, is the node's.
option(SHEARDEM_STATIC_CUDART "Link the CUDA runtime statically (CUDA builds)" ON)
if(SHEARDEM_STATIC_CUDART AND TARGET CUDA::cudart AND TARGET CUDA::cudart_static)
  get_target_property(_static CUDA::cudart_static IMPORTED_LOCATION)
  get_target_property(_deps CUDA::cudart_static INTERFACE_LINK_LIBRARIES)
  set_target_properties(CUDA::cudart PROPERTIES IMPORTED_LOCATION "${_static}" INTERFACE_LINK_LIBRARIES "${_deps}")
  message(STATUS "CUDA runtime: static (${_static})")
endif()

include(SheardemDependencies)
include(SheardemWarnings)

# ---- code generation (docs/performance.md): -fno-math-errno lets sqrt be one instruction (IEEE
# results unchanged); -march=native uses this CPU's vector units and FMA (measured +20-30 % in
# particle-steps/s on 2 AMD EPYC cores). Off for binaries that must run on other machines.
option(SHEARDEM_NATIVE "Compile host code for this machine's CPU (-march=native)" ON)
# The arithmetic as written (SHEARDEM_EXACT_ARITHMETIC, on by default): no contraction of a * b + c
# into a fused multiply-add (-ffp-contract=off on the host, --fmad=false in CUDA device code).
# C++ lets the compiler contract where it sees fit, so without it the last bits of a trajectory
# depend on -O, -march, -std and the shape of the code around a formula; with it every build of
# one backend and thread count gives the same bits (tests/physics/test_golden.cpp pins them).
# Measured cost on the host: none within the noise (docs/performance.md).
option(SHEARDEM_EXACT_ARITHMETIC "No FMA contraction: the same bits from every build (golden digests)" ON)
include(CheckCXXCompilerFlag)
if(SHEARDEM_EXACT_ARITHMETIC)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
  endif()
  if(Kokkos_ENABLE_CUDA)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:--fmad=false>)  # (nvcc_wrapper passes it to nvcc)
  endif()
endif()
add_feature_info(exact_arithmetic SHEARDEM_EXACT_ARITHMETIC "no FMA contraction (SHEARDEM_EXACT_ARITHMETIC)")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
  if(SHEARDEM_NATIVE AND NOT Kokkos_ENABLE_CUDA AND NOT CMAKE_CROSSCOMPILING)
    check_cxx_compiler_flag(-march=native SHEARDEM_HAS_MARCH_NATIVE)
    if(SHEARDEM_HAS_MARCH_NATIVE)
      add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
      # Eigen's AVX-512 paths trip GCC 12's -Wmaybe-uninitialized (false positives); the theory
      # stage's 4 x 4 matrices gain nothing from them
      add_compile_definitions(EIGEN_DONT_VECTORIZE)
    endif()
  endif()
endif()
add_feature_info(native SHEARDEM_HAS_MARCH_NATIVE "-march=native (SHEARDEM_NATIVE)")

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
