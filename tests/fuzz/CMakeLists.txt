# Standalone libFuzzer build of the deck parser (scripts/fuzz-deck drives it):
#   CC=clang CXX=clang++ cmake -S tests/fuzz -B build/fuzz -G Ninja && cmake --build build/fuzz
# Needs Debian's clang and libclang-rt-14-dev (libFuzzer + sanitizer runtimes), toml++, fmt.
cmake_minimum_required(VERSION 3.16)
project(sheardem_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the deck fuzzer needs clang++ (libFuzzer): configure with CXX=clang++")
endif()

find_package(tomlplusplus CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)

get_filename_component(SHEARDEM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
file(GLOB DECK_SOURCES CONFIGURE_DEPENDS ${SHEARDEM_ROOT}/src/deck/*.cpp)
add_executable(fuzz_deck fuzz_deck.cpp ${DECK_SOURCES})
target_include_directories(fuzz_deck PRIVATE ${SHEARDEM_ROOT}/src)
# toml++ and fmt in header-only form, so their parsing code is compiled here, instrumented
# for coverage and sanitized together with ours (Debian's shared toml++ would be opaque).
get_target_property(TOMLPP_INCLUDES tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(fuzz_deck SYSTEM PRIVATE ${TOMLPP_INCLUDES})
target_compile_definitions(fuzz_deck PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(fuzz_deck PRIVATE fmt::fmt-header-only)
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer -g -O1)
target_compile_options(fuzz_deck PRIVATE ${FUZZ_FLAGS} -Wall -Wextra)
target_link_options(fuzz_deck PRIVATE ${FUZZ_FLAGS})
