# comma2k19 example segment, csv/can_speed.csv ($GEOREG_DATA/trajectory/comma2k19_example1).
# speed_mps is the car's CAN speed (about 0.9 % low against the reference: the odometer scale
# error to calibrate); the four wheel speeds are kept as named scalars.
time: {column: t_boot_s, unit: s, scale: t_boot}   # same clock as imu.csv
odometer:
  speed: {column: speed_mps, unit: m/s}
scalars:
  wheel_fl: {column: wheel_fl_mps, unit: m/s}
  wheel_fr: {column: wheel_fr_mps, unit: m/s}
  wheel_rl: {column: wheel_rl_mps, unit: m/s}
  wheel_rr: {column: wheel_rr_mps, unit: m/s}
