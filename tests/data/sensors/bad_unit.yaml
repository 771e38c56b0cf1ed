# Wrong units header: deg/min is not a gyro unit.
time: {column: t, unit: s}
gyro:
  yaw_rate: {column: gz_dps, unit: deg/min}
