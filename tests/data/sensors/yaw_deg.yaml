# Synthetic: one yaw-rate column in deg/s (for the bad-CSV corpus and the deg/s conversion).
time: {column: t, unit: s, scale: test}
gyro:
  yaw_rate: {column: gz_dps, unit: deg/s}
