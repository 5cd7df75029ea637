# The GoogleTest suite. Put a test file in the folder that says what it is; no CMake edit needed:
#   unit/*.cpp     host-only unit tests (deck, io, ...), compiled once          label: unit
#   kernels/*.cpp  Kokkos kernel tests, compiled once per backend               label: unit
#   physics/*.cpp  physics tests (short runs), compiled once per backend        label: physics
#   slow/*.cpp     long physics runs, once per backend, not run by CI           label: slow
# A per-backend test sees `using TEST_EXECSPACE = Kokkos::<Backend>;` and the macro
# SHEARDEM_TEST_BACKEND ("Serial", "OpenMP", "Cuda"). OpenMP tests run with SHEARDEM_TEST_THREADS.
# The cuda preset (SHEARDEM_BACKENDS=Cuda) builds and registers them for the Cuda backend
# (scripts/gpu-check).
add_library(sheardem_gtest_main STATIC support/gtest_main.cpp)
target_link_libraries(sheardem_gtest_main PUBLIC GTest::gtest Kokkos::kokkos)
target_include_directories(sheardem_gtest_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(_enabled_backends "")
foreach(_b IN LISTS SHEARDEM_BACKENDS)
  string(TOUPPER ${_b} _B)
  if(_B STREQUAL "SERIAL" AND NOT Kokkos_DEVICES MATCHES "SERIAL")
    message(STATUS "sheardem tests: Kokkos has no Serial backend, skipping it")
  elseif(_B STREQUAL "OPENMP" AND NOT Kokkos_DEVICES MATCHES "OPENMP")
    message(STATUS "sheardem tests: Kokkos has no OpenMP backend, skipping it")
  elseif(_B STREQUAL "CUDA" AND NOT Kokkos_DEVICES MATCHES "CUDA")
    message(STATUS "sheardem tests: Kokkos has no Cuda backend, skipping it")
  else()
    list(APPEND _enabled_backends ${_b})
  endif()
endforeach()
message(STATUS "sheardem tests: backends ${_enabled_backends}")

function(sheardem_test_env _test _backend)
  if(_backend STREQUAL "OpenMP")
    set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT
                 "OMP_NUM_THREADS=${SHEARDEM_TEST_THREADS}" "OMP_PROC_BIND=false")
    # ctest -j must not run another test beside it: oversubscribed OpenMP barriers crawl
    set_property(TEST ${_test} PROPERTY PROCESSORS ${SHEARDEM_TEST_THREADS})
  else()
    set_property(TEST ${_test} APPEND PROPERTY ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
endfunction()

file(GLOB _unit CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
foreach(_src IN LISTS _unit)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE sheardem_core sheardem_gtest_main sheardem_warnings)
  target_compile_definitions(${_name} PRIVATE SHEARDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${_name} COMMAND ${_name})
  set_tests_properties(${_name} PROPERTIES LABELS unit TIMEOUT 300)
  sheardem_test_env(${_name} Serial)
endforeach()

# the scale-out test starts 3 MPI ranks at a time: give it the machine's cores
if(TEST test_sweep_mpi)
  set_tests_properties(test_sweep_mpi PROPERTIES PROCESSORS ${SHEARDEM_TEST_THREADS} TIMEOUT 900)
endif()

foreach(_kind kernels physics slow)
  if(_kind STREQUAL "physics")
    set(_label physics)
  elseif(_kind STREQUAL "slow")
    set(_label slow)
  else()
    set(_label unit)
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_kind}/*.cpp)
  foreach(_src IN LISTS _srcs)
    get_filename_component(_name ${_src} NAME_WE)
    foreach(_b IN LISTS _enabled_backends)
      set(_tu ${CMAKE_CURRENT_BINARY_DIR}/generated/${_name}_${_b}.cpp)
      file(WRITE ${_tu}.in
           "// generated: ${_name} on the ${_b} backend\n#include <Kokkos_Core.hpp>\n"
           "using TEST_EXECSPACE = Kokkos::${_b};\n#define SHEARDEM_TEST_BACKEND \"${_b}\"\n"
           "#include \"${_src}\"\n")
      configure_file(${_tu}.in ${_tu} COPYONLY)
      add_executable(${_name}_${_b} ${_tu})
      target_link_libraries(${_name}_${_b} PRIVATE sheardem_core sheardem_gtest_main sheardem_warnings)
      target_compile_definitions(${_name}_${_b} PRIVATE SHEARDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      add_test(NAME ${_name}_${_b} COMMAND ${_name}_${_b})
      set_tests_properties(${_name}_${_b} PROPERTIES LABELS ${_label} TIMEOUT 900)
      sheardem_test_env(${_name}_${_b} ${_b})
      if(NOT _kind STREQUAL "slow")
        list(APPEND _device_tus_${_b} ${_tu})
      endif()
    endforeach()
  endforeach()
endforeach()

# test_device_<B>: every kernels/ and physics/ test of one backend in one binary (not built by
# default, not registered with ctest). scripts/gpu-pack carries it to a GPU node, where one binary of
# ~20 MB fits the pack and 18 do not; scripts/gpu-check runs it there.
foreach(_b IN LISTS _enabled_backends)
  add_executable(test_device_${_b} EXCLUDE_FROM_ALL ${_device_tus_${_b}})
  target_link_libraries(test_device_${_b} PRIVATE sheardem_core sheardem_gtest_main sheardem_warnings)
  target_compile_definitions(test_device_${_b} PRIVATE SHEARDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
