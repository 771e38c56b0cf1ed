georeg_add_test(test_simulate_scene SOURCES test_simulate_scene.cpp LIBS georeg::pipeline)
