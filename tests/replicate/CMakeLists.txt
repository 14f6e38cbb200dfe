# The claims' rules (unit tests), and armlab-cli replicate end to end (issue 14).
armlab_add_test(armlab_claims_tests SOURCES test_claims.cpp)

# The end-to-end suite runs `replicate --quick` once for all its tests (SetUpTestSuite), so it is registered as one
# ctest entry rather than one per test: each entry would run the replication again.
add_executable(armlab_replicate_tests test_replicate.cpp)
target_link_libraries(armlab_replicate_tests PRIVATE armlab_core GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_options(armlab_replicate_tests PRIVATE -Wall -Wextra)
target_compile_definitions(armlab_replicate_tests PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>"
                           ARMLAB_RESULTS_MD_PATH="${PROJECT_SOURCE_DIR}/docs/results.md")
add_dependencies(armlab_replicate_tests armlab-cli)
if(TARGET armlab-figures)
  add_dependencies(armlab_replicate_tests armlab-figures)
endif()
add_test(NAME armlab_replicate_tests COMMAND armlab_replicate_tests)
set_tests_properties(armlab_replicate_tests PROPERTIES TIMEOUT 600 ENVIRONMENT QT_QPA_PLATFORM=offscreen)
