# libFuzzer targets (issue 17): the scenario parser with a capped run, the expression trajectories, and the IK and
# LMI command-line parsers. Built by scripts/fuzz with clang; the sanitizer and coverage flags for the whole build
# come from there (CMAKE_CXX_FLAGS), so armlab_core is instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ARMLAB_BUILD_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (see scripts/fuzz)")
endif()
function(armlab_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE armlab_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()
armlab_add_fuzzer(armlab_fuzz_scenario fuzz_scenario.cpp)
armlab_add_fuzzer(armlab_fuzz_expression fuzz_expression.cpp)
armlab_add_fuzzer(armlab_fuzz_cli fuzz_cli.cpp ${PROJECT_SOURCE_DIR}/app/cli/cli_command.cpp
                  ${PROJECT_SOURCE_DIR}/app/cli/cli_options.cpp ${PROJECT_SOURCE_DIR}/app/cli/ik_command.cpp
                  ${PROJECT_SOURCE_DIR}/app/cli/lmi_command.cpp)
target_link_libraries(armlab_fuzz_cli PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(armlab_fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/app/cli)
