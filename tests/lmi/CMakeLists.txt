# LMI gain analysis/synthesis on DSDP with independent Eigen certificates (issue 5), and the neural baselines of
# Table 4.1 (C9, C10).
armlab_add_test(armlab_lmi_tests SOURCES test_sdp.cpp test_gain_lmi.cpp test_apply_gains.cpp)
armlab_add_test(armlab_neural_tests SOURCES test_neural_controllers.cpp test_neural_closed_loop.cpp)
