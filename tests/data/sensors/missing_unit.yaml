time: {column: t, unit: s}
accel:
  x: {column: ax}
