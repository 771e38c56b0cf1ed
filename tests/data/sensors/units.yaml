# Synthetic: every unit conversion of the reader on one small file.
time: {column: t_ms, unit: ms, scale: test}
accel:
  x: {column: ax_g, unit: g}
odometer:
  speed: {column: v_kmh, unit: km/h}
scalars:
  rate_h: {column: gx_dph, unit: deg/h}
