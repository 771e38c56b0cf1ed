# A misspelt key ("unti") must be an error, not a silently unconverted column.
time: {column: t, unit: s}
gyro:
  yaw_rate: {column: gz_dps, unti: deg/s}
