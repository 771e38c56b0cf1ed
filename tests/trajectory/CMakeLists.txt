georeg_add_test(test_geodesy SOURCES test_geodesy.cpp LIBS georeg::trajectory)
georeg_add_test(test_time_series SOURCES test_time_series.cpp LIBS georeg::trajectory)
georeg_add_test(test_statistics SOURCES test_statistics.cpp LIBS georeg::trajectory)
georeg_add_test(test_calibration SOURCES test_calibration.cpp LIBS georeg::trajectory)
