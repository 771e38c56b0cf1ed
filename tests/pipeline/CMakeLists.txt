georeg_add_test(test_simulate_scene SOURCES test_simulate_scene.cpp LIBS georeg::pipeline)
georeg_add_test(test_georeference SOURCES test_georeference.cpp LIBS georeg::pipeline)
georeg_add_test(test_georeference_with_filter SOURCES test_georeference_with_filter.cpp LIBS georeg::pipeline)
georeg_add_test(test_boresight_calibration SOURCES test_boresight_calibration.cpp LIBS georeg::pipeline)
