# libFuzzer targets (ARMTUNE_FUZZ; the `fuzz` preset builds them with clang++-14, docs/testing.md).
# One binary per input kind — a config, an arm file, --set lines — so each has its own corpus
# (fuzz/corpus/<kind>), its own coverage feedback and its own crash files.
set(ARMTUNE_FUZZ_SECONDS 30 CACHE STRING "Seconds of the ctest fuzz run of each target (fuzz_<kind>_run)")

add_library(armtune_fuzz_support STATIC sandbox.cpp fuzz_support.cpp)
target_link_libraries(armtune_fuzz_support PUBLIC armtune_config PRIVATE nlohmann_json::nlohmann_json armtune_warnings)
target_compile_definitions(armtune_fuzz_support PRIVATE ARMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The config and --set targets run the command line's own loader (cli/load.cpp and the ensemble
# members it loads), not a copy of it.
add_library(armtune_fuzz_cli_load STATIC ${PROJECT_SOURCE_DIR}/cli/load.cpp ${PROJECT_SOURCE_DIR}/cli/ensemble.cpp
  ${PROJECT_SOURCE_DIR}/cli/limits.cpp)
target_include_directories(armtune_fuzz_cli_load PUBLIC ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(armtune_fuzz_cli_load PUBLIC armtune::armtune CLI11::CLI11 PRIVATE armtune_warnings)

foreach(kind config arm set)
  add_executable(fuzz_${kind} fuzz_${kind}.cpp)
  target_link_libraries(fuzz_${kind} PRIVATE armtune_fuzz_support armtune_warnings)
  if(kind STREQUAL "arm")
    target_link_libraries(fuzz_${kind} PRIVATE armtune_plants)
  else()
    target_link_libraries(fuzz_${kind} PRIVATE armtune_fuzz_cli_load)
  endif()
  target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer)
  # Every committed input once (crash reproducers stay fixed), then a short fuzz run.
  add_test(NAME fuzz_${kind}_corpus
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-target.sh $<TARGET_FILE:fuzz_${kind}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${kind}
            ${CMAKE_CURRENT_BINARY_DIR}/runs/${kind} 0)
  add_test(NAME fuzz_${kind}_run
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-target.sh $<TARGET_FILE:fuzz_${kind}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${kind}
            ${CMAKE_CURRENT_BINARY_DIR}/runs/${kind} ${ARMTUNE_FUZZ_SECONDS})
  set_tests_properties(fuzz_${kind}_run PROPERTIES TIMEOUT 600 LABELS fuzz DEPENDS fuzz_${kind}_corpus)
  set_tests_properties(fuzz_${kind}_corpus PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()
