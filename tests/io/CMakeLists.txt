georeg_add_test(test_io
  SOURCES
    test_pcd.cpp
    test_ply.cpp
    test_kitti_bin.cpp
    test_las.cpp
    test_uos_3d.cpp
    test_xyz_text.cpp
    test_lzf.cpp
    test_round_trip.cpp
    test_bad_input.cpp
    test_nmea.cpp
    test_gnss_fix_csv.cpp
    test_gins_gnss.cpp
    test_sensor_csv.cpp
    test_suspect_input.cpp
  LIBS georeg::io nlohmann_json::nlohmann_json)
