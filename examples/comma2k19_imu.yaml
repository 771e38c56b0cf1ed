# comma2k19 example segment, csv/imu.csv ($GEOREG_DATA/trajectory/comma2k19_example1).
# Device frame forward-right-down (x forward, y right, z down), NOT georeg's body frame
# (x forward, y left, z up): the frame change is the consumer's step, not the reader's.
# Rates (not increments). gyro_* are Android bias-corrected; the raw gyro_uncal_* and
# Android's bias estimates are kept as named scalars.
time: {column: t_boot_s, unit: s, scale: t_boot}   # seconds since phone boot (monotonic)
gyro:
  x: {column: gyro_fwd_radps, unit: rad/s}
  y: {column: gyro_right_radps, unit: rad/s}
  z: {column: gyro_down_radps, unit: rad/s}
accel:                                               # specific force, at rest acc_down ~ -9.7
  x: {column: acc_fwd_mps2, unit: m/s^2}
  y: {column: acc_right_mps2, unit: m/s^2}
  z: {column: acc_down_mps2, unit: m/s^2}
scalars:
  gyro_uncal_fwd: {column: gyro_uncal_fwd_radps, unit: rad/s}
  gyro_uncal_right: {column: gyro_uncal_right_radps, unit: rad/s}
  gyro_uncal_down: {column: gyro_uncal_down_radps, unit: rad/s}
  gyro_bias_fwd: {column: gyro_bias_fwd_radps, unit: rad/s}
  gyro_bias_right: {column: gyro_bias_right_radps, unit: rad/s}
  gyro_bias_down: {column: gyro_bias_down_radps, unit: rad/s}
