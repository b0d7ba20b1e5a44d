# Google Benchmark programs (ARMTUNE_BUILD_BENCH=ON; see docs/benchmarks.md and scripts/bench-report).
#   armtune_bench        dynamics, plant steps, closed loop, peers (raw ODE, MuJoCo when found),
#                        tuning-cost throughput on the thread pool
#   armtune_bench_optim  optimiser overhead per evaluation (pagmo2's pso when found)
#   armtune_mujoco_process  a whole MuJoCo RK4 process, the peer of a whole `armtune simulate`
# Peers are optional: MuJoCo (Debian's CMake package names a missing include directory, so the
# header and library are found directly) and pagmo2.
find_package(benchmark REQUIRED)

find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  set(ARMTUNE_BENCH_MUJOCO ON)
  message(STATUS "armtune bench: MuJoCo peer enabled (${MUJOCO_LIBRARY})")
else()
  set(ARMTUNE_BENCH_MUJOCO OFF)
  message(STATUS "armtune bench: MuJoCo not found, peer benchmarks without it (scripts/setup-bench)")
endif()

find_package(pagmo CONFIG QUIET)
if(TARGET Pagmo::pagmo)
  message(STATUS "armtune bench: pagmo2 peer enabled")
else()
  message(STATUS "armtune bench: pagmo2 not found, optimiser benchmarks without it (scripts/setup-bench)")
endif()

add_library(armtune_bench_support STATIC
  bench_support.cpp raw_ode_arm.cpp)
target_include_directories(armtune_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(armtune_bench_support PUBLIC ARMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(armtune_bench_support PUBLIC armtune_toolkit PkgConfig::ODE PRIVATE armtune_warnings)

set(bench_srcs bench_dynamics.cpp bench_proto.cpp bench_peers.cpp bench_closed_loop.cpp bench_throughput.cpp
  bench_lanes.cpp)
if(ARMTUNE_BENCH_MUJOCO)
  list(APPEND bench_srcs mujoco_stepper.cpp)
endif()
add_executable(armtune_bench ${bench_srcs})
target_link_libraries(armtune_bench PRIVATE armtune_bench_support armtune_optimisers benchmark::benchmark_main
  armtune_warnings)
if(ARMTUNE_BENCH_MUJOCO)
  target_compile_definitions(armtune_bench PRIVATE ARMTUNE_BENCH_HAVE_MUJOCO)
  target_include_directories(armtune_bench SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(armtune_bench PRIVATE ${MUJOCO_LIBRARY})
  # The whole-process peer of `armtune simulate` (MuJoCo only: no armtune code in it).
  add_executable(armtune_mujoco_process mujoco_process.cpp)
  target_include_directories(armtune_mujoco_process SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(armtune_mujoco_process PRIVATE ${MUJOCO_LIBRARY} armtune_warnings)
endif()

add_executable(armtune_bench_optim bench_optim.cpp)
target_link_libraries(armtune_bench_optim PRIVATE armtune_optimisers benchmark::benchmark_main armtune_warnings)
if(TARGET Pagmo::pagmo)
  target_compile_definitions(armtune_bench_optim PRIVATE ARMTUNE_BENCH_HAVE_PAGMO)
  target_link_libraries(armtune_bench_optim PRIVATE Pagmo::pagmo)
endif()
