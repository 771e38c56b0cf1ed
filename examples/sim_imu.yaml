# Simulated drive, imu.csv (trajectory::write_simulated_drive, pipeline/simulation/simulate.hpp).
# Body frame is georeg's own: x forward, y left, z up (FLU), so no frame change is needed.
# Rates (not increments) at each sample time: gyro = omega_ib^b (incl. Earth rotation),
# accel = specific force f^b (at rest accel_z ~ +9.81).
time: {column: t_s, unit: s, scale: relative}   # seconds from the start of the simulated drive
gyro:
  x: {column: gyro_x_radps, unit: rad/s}
  y: {column: gyro_y_radps, unit: rad/s}
  z: {column: gyro_z_radps, unit: rad/s}
accel:
  x: {column: accel_x_mps2, unit: m/s^2}
  y: {column: accel_y_mps2, unit: m/s^2}
  z: {column: accel_z_mps2, unit: m/s^2}
