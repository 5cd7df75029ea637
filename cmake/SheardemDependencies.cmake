# Dependencies as imported targets, Cabana style: each found quietly through its Debian package;
# SHEARDEM_REQUIRE_<X> turns a missing one into a configure error (CI sets SHEARDEM_REQUIRE_ALL),
# SHEARDEM_ENABLE_<X> records the result and goes into the config header.
include_guard(GLOBAL)

macro(sheardem_dependency NAME DESCRIPTION CORE)
  if(${CORE})
    option(SHEARDEM_REQUIRE_${NAME} "Require ${NAME}" ON)
  else()
    option(SHEARDEM_REQUIRE_${NAME} "Require ${NAME}" ${SHEARDEM_REQUIRE_ALL})
  endif()
  if(SHEARDEM_REQUIRE_ALL)
    set(SHEARDEM_REQUIRE_${NAME} ON)
  endif()
endmacro()

macro(sheardem_dependency_result NAME FOUND_VAR PKG DESCRIPTION)
  if(${FOUND_VAR})
    set(SHEARDEM_ENABLE_${NAME} ON)
  else()
    set(SHEARDEM_ENABLE_${NAME} OFF)
    if(SHEARDEM_REQUIRE_${NAME})
      message(FATAL_ERROR "sheardem: ${NAME} (${DESCRIPTION}) is required but was not found. "
                          "On Debian: apt-get install ${PKG}  (or set -DSHEARDEM_REQUIRE_${NAME}=OFF)")
    endif()
  endif()
  add_feature_info(${NAME} SHEARDEM_ENABLE_${NAME} "${DESCRIPTION} [Debian: ${PKG}]")
endmacro()

# toml++ (input decks) -- core
sheardem_dependency(TOMLPP "input decks" ON)
find_package(tomlplusplus CONFIG QUIET)
sheardem_dependency_result(TOMLPP tomlplusplus_FOUND libtomlplusplus-dev "TOML input decks")

# CLI11 (command line) -- core
sheardem_dependency(CLI11 "command line" ON)
find_package(CLI11 CONFIG QUIET)
sheardem_dependency_result(CLI11 CLI11_FOUND libcli11-dev "command line parsing")

# fmt -- core
sheardem_dependency(FMT "formatting" ON)
find_package(fmt CONFIG QUIET)
sheardem_dependency_result(FMT fmt_FOUND libfmt-dev "text formatting")

# HDF5 (C, serial) -- core: every run writes HDF5
sheardem_dependency(HDF5 "HDF5 output" ON)
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 QUIET COMPONENTS C)
if(HDF5_FOUND AND NOT TARGET sheardem::hdf5)
  add_library(sheardem::hdf5 INTERFACE IMPORTED)
  target_include_directories(sheardem::hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_link_libraries(sheardem::hdf5 INTERFACE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
  target_compile_definitions(sheardem::hdf5 INTERFACE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
endif()
sheardem_dependency_result(HDF5 HDF5_FOUND libhdf5-dev "HDF5 time series, snapshots, checkpoints")

# FFTW3 (spectrum stage)
sheardem_dependency(FFTW "FFT" ON)
find_package(FFTW3 QUIET)
sheardem_dependency_result(FFTW FFTW3_FOUND libfftw3-dev "FFTs of the fast spectrum path")

# Eigen (theory stage)
sheardem_dependency(EIGEN "dense eigenproblems" ON)
find_package(Eigen3 3.3 CONFIG QUIET)
sheardem_dependency_result(EIGEN Eigen3_FOUND libeigen3-dev "dense eigenproblems of the theory stage")

# GoogleTest
sheardem_dependency(GTEST "tests" OFF)
find_package(GTest QUIET)
sheardem_dependency_result(GTEST GTest_FOUND "libgtest-dev googletest" "the GoogleTest suite")

# Google Benchmark
sheardem_dependency(BENCHMARK "benchmarks" OFF)
find_package(benchmark CONFIG QUIET)
sheardem_dependency_result(BENCHMARK benchmark_FOUND libbenchmark-dev "benchmarks")

# MPI (sweeps over ranks, docs/scale-out.md): optional; SHEARDEM_MPI=OFF leaves it out even where
# it is installed (the sanitizer build: Open MPI's own allocations are not ours to leak-check).
option(SHEARDEM_MPI "Build the MPI sweep scheduler where MPI is found" ON)
if(SHEARDEM_MPI)
  sheardem_dependency(MPI "MPI sweeps" OFF)
  find_package(MPI QUIET COMPONENTS CXX)
  sheardem_dependency_result(MPI MPI_CXX_FOUND "libopenmpi-dev openmpi-bin" "sweeps over MPI ranks (mpirun / srun)")
else()
  set(SHEARDEM_ENABLE_MPI OFF)
  add_feature_info(MPI SHEARDEM_ENABLE_MPI "sweeps over MPI ranks: left out (SHEARDEM_MPI=OFF)")
endif()

foreach(_core TOMLPP CLI11 FMT HDF5 FFTW EIGEN)
  if(NOT SHEARDEM_ENABLE_${_core})
    message(FATAL_ERROR "sheardem cannot build without ${_core}")
  endif()
endforeach()
