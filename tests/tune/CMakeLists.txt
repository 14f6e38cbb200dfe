# Gain tuning (issue 15, item 4): the NLopt wrapper on problems with closed-form minima and the tuning spec in
# process; armlab-cli tune end to end (direction of improvement, exact reproduction by 'run', determinism).
armlab_add_test(armlab_tune_tests SOURCES test_optimiser.cpp test_tune_spec.cpp test_ik_tune_spec.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(armlab_tune_tests PRIVATE ARMLAB_TUNING_DIR="${PROJECT_SOURCE_DIR}/resources/tuning")
armlab_add_test(armlab_tune_cli_tests SOURCES test_tune_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(armlab_tune_cli_tests PRIVATE ARMLAB_CLI_PATH="$<TARGET_FILE:armlab-cli>")
add_dependencies(armlab_tune_cli_tests armlab-cli)
