# Library targets. Each folder of src/ is one concern; every .cpp in it is compiled (CONFIGURE_DEPENDS
# globs, so adding a file needs no CMake edit).
# sheardem_deck: the deck parser, no Kokkos (built alone by the fuzzer).
file(GLOB SHEARDEM_DECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deck/*.cpp)
add_library(sheardem_deck STATIC ${SHEARDEM_DECK_SOURCES})
target_include_directories(sheardem_deck PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sheardem_deck PUBLIC tomlplusplus::tomlplusplus fmt::fmt PRIVATE sheardem_warnings)

# sheardem_io: HDF5 + XDMF files from plain host arrays, no Kokkos.
file(GLOB SHEARDEM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(sheardem_io STATIC ${SHEARDEM_IO_SOURCES})
target_include_directories(sheardem_io PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sheardem_io PUBLIC sheardem::hdf5 fmt::fmt PRIVATE sheardem_warnings)

# sheardem_core: system, physics, stages (Kokkos), kernels/ headers.
file(GLOB SHEARDEM_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/system/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/stages/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/spectrum/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/theory/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
# sweep/mpi/: the MPI scheduler, only in builds with MPI (SHEARDEM_ENABLE_MPI)
if(SHEARDEM_ENABLE_MPI)
  file(GLOB _mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/mpi/*.cpp)
  list(APPEND SHEARDEM_CORE_SOURCES ${_mpi_sources})
endif()
add_library(sheardem_core STATIC ${SHEARDEM_CORE_SOURCES})
target_include_directories(sheardem_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}
                           ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sheardem_core PUBLIC Kokkos::kokkos sheardem_deck sheardem_io fmt::fmt FFTW3::fftw3 Eigen3::Eigen
                      PRIVATE sheardem_warnings)
if(SHEARDEM_ENABLE_MPI)
  target_link_libraries(sheardem_core PUBLIC MPI::MPI_CXX)
endif()

# CUDA builds compile with nvcc_wrapper; host-only sources (the deck parser, the sweep runner, file
# I/O: no Kokkos) go to the host compiler alone (`--host-only`), which also keeps toml++ away from
# nvcc (toml++ 3.3's headers do not compile under nvcc 13).
if(CMAKE_CXX_COMPILER MATCHES "nvcc_wrapper")
  target_compile_options(sheardem_deck PRIVATE --host-only)
  target_compile_options(sheardem_io PRIVATE --host-only)
  file(GLOB _host_only CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.cpp)
  # sweep/mpi/ is not host-only: it asks the CUDA runtime for the node's device count
  set_source_files_properties(${_host_only} PROPERTIES COMPILE_OPTIONS --host-only)
endif()

file(GLOB SHEARDEM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(sheardem ${SHEARDEM_CLI_SOURCES})
target_link_libraries(sheardem PRIVATE sheardem_core CLI11::CLI11 sheardem_warnings)
set_target_properties(sheardem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
