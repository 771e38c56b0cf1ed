# comma2k19 example segment, csv/gnss_ublox_fix.csv ($GEOREG_DATA/trajectory/comma2k19_example1):
# the u-blox fixes on the logger's boot clock (the same clock as imu.csv and can_speed.csv, which
# `georeg sensors calibrate` needs). Geodetic WGS 84, ellipsoidal height; speed and bearing are the
# receiver's Doppler speed and course over ground.
time: {column: t_boot_s, unit: s, scale: t_boot}
scalars:
  lat: {column: lat_deg, unit: deg}
  lon: {column: lon_deg, unit: deg}
  height: {column: alt_ellipsoid_m, unit: m}
  speed: {column: speed_mps, unit: m/s}
  course: {column: bearing_deg, unit: deg}
