# One executable for the trajectory tests, one file per component (the comma2k19 and planar runs go
# through the pipeline's trajectory configuration).
georeg_add_test(test_trajectory
  SOURCES
    test_geodesy.cpp test_time_series.cpp test_statistics.cpp test_calibration.cpp test_kalman_update.cpp
    test_variance_components.cpp test_simulate.cpp test_evaluate.cpp test_pose_trajectory_io.cpp
    test_ins_simulated.cpp test_ins_comma2k19.cpp test_planar_filter.cpp
  LIBS georeg::pipeline georeg::simulation georeg::trajectory)
