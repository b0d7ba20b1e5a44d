cmake_minimum_required(VERSION 3.20)
project(armtune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ARMTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ARMTUNE_BUILD_BENCH "Build the Google Benchmark programs in bench/" OFF)
option(ARMTUNE_NATIVE "Compile with -march=native (benchmarks; results stay deterministic per machine)" OFF)
option(ARMTUNE_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang: the fuzz preset, docs/testing.md)" OFF)
if(ARMTUNE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ARMTUNE_FUZZ needs clang (libFuzzer): cmake --preset fuzz uses clang++-14")
  endif()
  # Every library the targets link is instrumented for libFuzzer's coverage and checked by the
  # sanitizers; only the fuzz executables link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(xsimd 8 REQUIRED)  # header-only SIMD library of the lane kernels (plants/src/lanes)
find_package(urdfdom REQUIRED)  # URDF arms (liburdfdom-dev); its config pulls in console_bridge

add_library(armtune_warnings INTERFACE)
target_compile_options(armtune_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(ARMTUNE_NATIVE)
  target_compile_options(armtune_warnings INTERFACE -march=native)
endif()

# armtune_add_module(<folder> [PUBLIC deps...] [PRIVATE deps...]): one library target per
# folder, sources globbed from <folder>/src (readers in <folder>/src/readers), public headers
# under <folder>/include/armtune/<folder>. A dependency that no public header exposes is PRIVATE.
function(armtune_add_module folder)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/src/*.cpp)
  add_library(armtune_${folder} ${srcs})
  add_library(armtune::${folder} ALIAS armtune_${folder})
  set_target_properties(armtune_${folder} PROPERTIES EXPORT_NAME ${folder})
  target_include_directories(armtune_${folder} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${folder}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(armtune_${folder} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:armtune_warnings>)
  install(DIRECTORY ${folder}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Lane kernels (docs/lanes.md): every source under */src/lanes is compiled without floating-point
# contraction (no fused multiply-add), and the per-target translation units *_avx2.cpp and
# *_avx512.cpp with their target's instruction sets; the target is chosen at run time
# (plants/include/armtune/plants/lanes/simd_target.hpp). Same bits on every target.
file(GLOB_RECURSE armtune_lane_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/src/lanes/*.cpp)
# The per-target units are optimised in the debug preset too: unoptimised, they would
# emit xsimd's inline helpers that are not templated on the target (constants, bit casts) as
# weak symbols, which the linker could hand to another target's caller (tests/lanes_symbols.sh).
foreach(src ${armtune_lane_srcs})
  set(opts -ffp-contract=off -falign-functions=64)
  if(src MATCHES "_(sse2|avx2|avx512)\\.cpp$")
    list(APPEND opts $<$<CONFIG:Debug>:-O2> -Wno-maybe-uninitialized)  # GCC 12: false positives in xsimd
  endif()
  if(src MATCHES "_avx2\\.cpp$")
    list(APPEND opts -mavx2)
  elseif(src MATCHES "_avx512\\.cpp$")
    list(APPEND opts -mavx512f -mavx512cd -mavx512dq -mavx512bw -Wno-uninitialized)  # GCC 12: false positives in the AVX-512 intrinsics
  endif()
  set_source_files_properties(${src} PROPERTIES COMPILE_OPTIONS "${opts}")
endforeach()

# Version (configure time) and git revision (every build: cmake/git_revision.cmake writes
# generated/git_revision.cpp when HEAD or the tree's cleanliness changed), for run records and
# `armtune --version`.
set(ARMTUNE_GIT_REVISION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.cpp)
add_custom_target(armtune_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${ARMTUNE_GIT_REVISION_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${ARMTUNE_GIT_REVISION_CPP}
  COMMENT "git revision" VERBATIM)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/armtune/version.hpp @ONLY)

# Dependencies point one way: config <- plants <- toolkit <- optimisers <- analysis <- cli.
# toml++ is seen only by config/src, ODE and urdfdom only by plants/src (the headers forward-declare).
# The fuzz build links Debian's toml++ library like every other build: compiled into the config
# module (header-only mode, instrumented), toml++ 3.3.0 stops the fuzzer at its own known defects
# (docs/testing.md, tests/test_config_fuzz_regressions.cpp) before it reaches armtune's code.
armtune_add_module(config PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus)
target_include_directories(armtune_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_sources(armtune_config PRIVATE ${ARMTUNE_GIT_REVISION_CPP})
add_dependencies(armtune_config armtune_git_revision)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/armtune/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/armtune)
armtune_add_module(plants PUBLIC armtune_config Eigen3::Eigen PRIVATE PkgConfig::ODE Threads::Threads urdfdom::urdfdom_model)
# The URDF side table's defaults (configs/arms/urdf-defaults.toml) are compiled into the plants
# library: a URDF anywhere on disk gets them without armtune having to find its configs folder,
# and the values stay written in one place, the TOML file.
set(ARMTUNE_URDF_DEFAULTS_FILE ${CMAKE_CURRENT_SOURCE_DIR}/configs/arms/urdf-defaults.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ARMTUNE_URDF_DEFAULTS_FILE})
file(READ ${ARMTUNE_URDF_DEFAULTS_FILE} ARMTUNE_URDF_DEFAULTS)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated_private/urdf_side_table.hpp CONTENT
  "// Generated by CMakeLists.txt from configs/arms/urdf-defaults.toml: edit that file.\n#pragma once\nnamespace armtune {\ninline constexpr const char* kUrdfSideTableDefaults = R\"armtune_toml(@ARMTUNE_URDF_DEFAULTS@)armtune_toml\";\n}  // namespace armtune\n"
  @ONLY)
target_include_directories(armtune_plants PRIVATE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated_private>)
# Debian's xsimd target names a non-existent link library (xtl): use its include directory only.
target_include_directories(armtune_plants SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
armtune_add_module(toolkit PUBLIC armtune_plants nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(armtune_toolkit SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
armtune_add_module(optimisers PUBLIC armtune_toolkit Threads::Threads PRIVATE NLopt::nlopt)
armtune_add_module(analysis PUBLIC armtune_optimisers PRIVATE Ceres::ceres)

add_library(armtune_all INTERFACE)
add_library(armtune::armtune ALIAS armtune_all)
set_target_properties(armtune_all PROPERTIES EXPORT_NAME armtune)
target_link_libraries(armtune_all INTERFACE armtune_config armtune_plants armtune_toolkit armtune_optimisers armtune_analysis)

# The command line: its own target, the only code that sees every module.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(armtune_cli ${cli_srcs})
set_target_properties(armtune_cli PROPERTIES OUTPUT_NAME armtune)
target_link_libraries(armtune_cli PRIVATE armtune::armtune CLI11::CLI11 armtune_warnings ${CMAKE_DL_LIBS})
# Modules the binary opens only for the commands that need them (cli/module_loader.hpp): beside
# the binary in the build tree, in <libdir>/armtune when installed.
file(RELATIVE_PATH armtune_module_dir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/armtune)
target_compile_definitions(armtune_cli PRIVATE ARMTUNE_MODULE_DIR="${armtune_module_dir}")
# The Ceres solve of the curve fits (analysis/curve_solver.hpp) as the module armtune_curve_fit.so:
# the binary defines detail::solve_curve by opening it (cli/curve_solver_module.cpp), so it takes
# no copy of curve_solver_ceres.cpp from the analysis library, and --as-needed then drops the
# shared libraries only Ceres uses (glog, SuiteSparse, LAPACK) from what every command loads.
add_library(armtune_curve_fit MODULE ${CMAKE_CURRENT_SOURCE_DIR}/analysis/src/curve_solver_ceres.cpp)
set_target_properties(armtune_curve_fit PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(armtune_curve_fit PRIVATE -Wl,--exclude-libs,ALL)  # libceres.a keeps its symbols to itself
target_include_directories(armtune_curve_fit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/analysis/include)
target_compile_definitions(armtune_curve_fit PRIVATE ARMTUNE_CURVE_FIT_MODULE=1)
target_link_libraries(armtune_curve_fit PRIVATE Ceres::ceres armtune_warnings)
add_dependencies(armtune_cli armtune_curve_fit)
target_link_options(armtune_cli PRIVATE -Wl,--as-needed)
install(TARGETS armtune_curve_fit LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/armtune)
# `--mpi` (issue 15): on when an MPI is found (Debian: libopenmpi-dev). Its driver lives in
# cli/mpi/, outside the cli/*.cpp glob, so a binary without MPI has none of its code.
find_package(MPI COMPONENTS CXX QUIET)
option(ARMTUNE_MPI "Build armtune's --mpi job distribution (needs MPI, e.g. libopenmpi-dev)" ${MPI_CXX_FOUND})
if(ARMTUNE_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "ARMTUNE_MPI is ON but no MPI was found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
  # The MPI calls are a module the binary opens only under --mpi (cli/mpi/mpi_transport.hpp), so
  # every other command starts without loading Open MPI. It sits next to the binary in the build
  # tree and in <libdir>/armtune when installed.
  add_library(armtune_mpi MODULE ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi/mpi_transport.cpp)
  set_target_properties(armtune_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  target_link_libraries(armtune_mpi PRIVATE MPI::MPI_CXX armtune_warnings)
  add_dependencies(armtune_cli armtune_mpi)
  target_sources(armtune_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi/job_list_mpi.cpp)
  target_compile_definitions(armtune_cli PRIVATE ARMTUNE_WITH_MPI=1)
  install(TARGETS armtune_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/armtune)
  message(STATUS "armtune: --mpi enabled (${MPIEXEC_EXECUTABLE})")
endif()

install(TARGETS armtune_config armtune_plants armtune_toolkit armtune_optimisers armtune_analysis armtune_all
  EXPORT armtuneTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS armtune_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT armtuneTargets NAMESPACE armtune:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armtune)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/armtuneConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/armtuneConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armtune)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/armtuneConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/armtuneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/armtuneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armtune)

if(ARMTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARMTUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ARMTUNE_FUZZ)
  set_target_properties(armtune_cli PROPERTIES EXCLUDE_FROM_ALL ON)  # the fuzz build needs only the libraries
  set_target_properties(armtune_curve_fit PROPERTIES EXCLUDE_FROM_ALL ON)
  if(TARGET armtune_mpi)
    set_target_properties(armtune_mpi PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
  enable_testing()
  add_subdirectory(fuzz)
endif()
