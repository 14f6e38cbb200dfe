# State estimators in the feedback path (issue 15 item 1).
armlab_add_test(armlab_estimation_tests SOURCES test_estimators.cpp)
# Interposes malloc to count allocations: its own executable.
armlab_add_test(armlab_estimation_allocation_tests SOURCES test_estimator_allocations.cpp)
