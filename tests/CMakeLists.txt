find_package(GTest REQUIRED)
# Per-test time limit: sanitizer (Debug) builds run the closed-loop tests ~10x slower.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(ARMTUNE_TEST_TIMEOUT 1800)
else()
  set(ARMTUNE_TEST_TIMEOUT 300)
endif()
include(GoogleTest)
# One test program per tests/test_<module>_<topic>.cpp; it links only its module (and what that
# module depends on), so a module's tests build without the folders above it.
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# MuJoCo is an optional test oracle (libmujoco-dev): test_plants_mujoco builds only where it is
# found. Debian's CMake package names a missing include directory, so header and library are
# found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  message(STATUS "armtune tests: MuJoCo oracle enabled (${MUJOCO_LIBRARY})")
else()
  message(STATUS "armtune tests: MuJoCo not found, test_plants_mujoco not built")
  list(FILTER test_srcs EXCLUDE REGEX "test_plants_mujoco\\.cpp$")
endif()
# The MPI tests run mpirun: built only with armtune's --mpi (ARMTUNE_MPI, top-level CMakeLists).
if(NOT ARMTUNE_MPI)
  list(FILTER test_srcs EXCLUDE REGEX "test_cli_mpi\\.cpp$")
endif()
foreach(src ${test_srcs})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^test_([a-z]+)_" _ ${name})
  set(module ${CMAKE_MATCH_1})
  add_executable(${name} ${src})
  if(module STREQUAL "cli")
    target_link_libraries(${name} PRIVATE armtune::armtune)
    add_dependencies(${name} armtune_cli)
  elseif(module MATCHES "^(config|plants|toolkit|optimisers|analysis)$")
    target_link_libraries(${name} PRIVATE armtune_${module})
  else()
    message(FATAL_ERROR "${name}: test files are named test_<config|plants|toolkit|optimisers|analysis|cli>_<topic>.cpp")
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock armtune_warnings)
  if(name STREQUAL "test_plants_mujoco")
    target_include_directories(${name} SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
    target_link_libraries(${name} PRIVATE ${MUJOCO_LIBRARY})
  endif()
  target_compile_definitions(${name} PRIVATE ARMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARMTUNE_CLI="${CMAKE_BINARY_DIR}/bin/armtune")
  if(name STREQUAL "test_cli_mpi")
    target_compile_definitions(${name} PRIVATE ARMTUNE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARMTUNE_TEST_TIMEOUT})
endforeach()

# The installed package works from another CMake project (examples/consumer).
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/find_package_consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)

# The per-target lane kernels define no code another translation unit could share (see the script).
add_test(NAME lanes_symbols
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lanes_symbols.sh $<TARGET_FILE:armtune_plants> $<TARGET_FILE:armtune_toolkit>)
