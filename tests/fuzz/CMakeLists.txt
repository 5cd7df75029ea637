# Standalone libFuzzer builds (scripts/fuzz-deck drives them; scripts/fuzz-readers runs the readers):
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build/fuzz -G Ninja [-DKokkos_ROOT=<prefix>]
#   cmake --build build/fuzz
# fuzz_deck: the deck parser (toml++, fmt). fuzz_checkpoint, fuzz_snapshot: the HDF5 readers on
# files built from mutated datasets; fuzz_dump: the LAMMPS dump parser on raw bytes (these need
# HDF5, and fuzz_dump the Kokkos headers for Box::wrap). Debian: clang libclang-rt-14-dev
# libomp-14-dev libhdf5-dev libtomlplusplus-dev libfmt-dev.
cmake_minimum_required(VERSION 3.16)
project(sheardem_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzers need clang++ (libFuzzer): configure with CXX=clang++")
endif()
option(SHEARDEM_FUZZ_READERS "build the reader fuzzers (HDF5, Kokkos headers)" ON)

find_package(tomlplusplus CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

get_filename_component(SHEARDEM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer -g -O1)

file(GLOB DECK_SOURCES CONFIGURE_DEPENDS ${SHEARDEM_ROOT}/src/deck/*.cpp)
add_executable(fuzz_deck fuzz_deck.cpp ${DECK_SOURCES})
target_include_directories(fuzz_deck PRIVATE ${SHEARDEM_ROOT}/src)
# toml++ and fmt in header-only form, so their parsing code is compiled here, instrumented
# for coverage and sanitized together with ours (Debian's shared toml++ would be opaque).
get_target_property(TOMLPP_INCLUDES tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(fuzz_deck SYSTEM PRIVATE ${TOMLPP_INCLUDES})
target_compile_definitions(fuzz_deck PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(fuzz_deck PRIVATE fmt::fmt-header-only)
target_compile_options(fuzz_deck PRIVATE ${FUZZ_FLAGS} -Wall -Wextra)
target_link_options(fuzz_deck PRIVATE ${FUZZ_FLAGS})

if(NOT SHEARDEM_FUZZ_READERS)
  return()
endif()

# ---- the readers --------------------------------------------------------------------------------
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS C)
# Kokkos: headers only (spectrum/input.cpp wraps positions with the inline Box::wrap); the
# bootstrapped one of scripts/setup unless Kokkos_ROOT says otherwise.
find_path(SHEARDEM_FUZZ_KOKKOS_INCLUDE Kokkos_Core.hpp
          HINTS ${Kokkos_ROOT}/include $ENV{Kokkos_ROOT}/include
                ${SHEARDEM_ROOT}/build/.deps/kokkos-3.4.01-openmp/include NO_DEFAULT_PATH)
if(NOT SHEARDEM_FUZZ_KOKKOS_INCLUDE)
  message(FATAL_ERROR "fuzz_dump needs the Kokkos headers: run scripts/setup first or pass -DKokkos_ROOT=<prefix>")
endif()

# sheardem/config.hpp as the main build writes it (format_check.cpp puts the version in files)
file(STRINGS ${SHEARDEM_ROOT}/CMakeLists.txt _project_line REGEX "^project\\(sheardem VERSION")
string(REGEX REPLACE ".*VERSION ([0-9.]+).*" "\\1" PROJECT_VERSION "${_project_line}")
configure_file(${SHEARDEM_ROOT}/cmake/sheardem_config.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/sheardem/config.hpp)

# The io layer, compiled here with the fuzzers' instrumentation (HDF5 itself is not instrumented).
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${SHEARDEM_ROOT}/src/io/*.cpp)
add_library(fuzz_io STATIC ${IO_SOURCES})
target_include_directories(fuzz_io PUBLIC ${SHEARDEM_ROOT}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(fuzz_io SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fuzz_io PUBLIC ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(fuzz_io PUBLIC ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES} fmt::fmt-header-only)
# -fsanitize=fuzzer-no-link: coverage and sanitizers in the library, libFuzzer's main only in the
# executables
target_compile_options(fuzz_io PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)

foreach(_target checkpoint snapshot dump)
  add_executable(fuzz_${_target} readers/fuzz_${_target}.cpp)
  target_include_directories(fuzz_${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/readers)
  target_link_libraries(fuzz_${_target} PRIVATE fuzz_io)
  target_compile_options(fuzz_${_target} PRIVATE ${FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(fuzz_${_target} PRIVATE ${FUZZ_FLAGS})
endforeach()
target_sources(fuzz_dump PRIVATE ${SHEARDEM_ROOT}/src/spectrum/input.cpp)
target_include_directories(fuzz_dump SYSTEM PRIVATE ${SHEARDEM_FUZZ_KOKKOS_INCLUDE})
target_compile_options(fuzz_dump PRIVATE -fopenmp -Wno-bitwise-conditional-parentheses)
target_link_options(fuzz_dump PRIVATE -fopenmp)
