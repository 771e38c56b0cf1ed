# Synthetic: angle increments (deg per sample) and odometer pulses (per sample interval).
time: {column: t_ms, unit: ms}
gyro:
  increments: true
  z: {column: dang_deg, unit: deg}
odometer:
  pulses: {column: ticks, pulses_per_m: 100}
