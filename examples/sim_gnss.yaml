# Simulated drive, gnss.csv (trajectory::write_simulated_drive, pipeline/simulation/simulate.hpp).
# Antenna positions: WGS 84 geodetic (ellipsoidal height) and the same fix in the tangent frame t
# (ENU at the drive's origin, truth_constants.yaml). sigma_* are the simulated white-noise sigmas.
time: {column: t_s, unit: s, scale: relative}   # same clock as imu.csv
scalars:
  lat: {column: lat_deg, unit: deg}
  lon: {column: lon_deg, unit: deg}
  height: {column: height_m, unit: m}
  east: {column: east_m, unit: m}
  north: {column: north_m, unit: m}
  up: {column: up_m, unit: m}
  sigma_h: {column: sigma_h_m, unit: m}
  sigma_v: {column: sigma_v_m, unit: m}
