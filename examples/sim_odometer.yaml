# Simulated drive, odometer.csv (trajectory::write_simulated_drive, pipeline/simulation/simulate.hpp).
# Forward speed of the odometer's lever-arm point, measured = (1 + scale_error) true + noise;
# the true scale error and lever arm are in truth_constants.yaml beside it.
time: {column: t_s, unit: s, scale: relative}   # same clock as imu.csv
odometer:
  speed: {column: speed_mps, unit: m/s}
