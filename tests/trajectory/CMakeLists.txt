georeg_add_test(test_geodesy SOURCES test_geodesy.cpp LIBS georeg::trajectory)
