# georeg trajectory --config examples/comma2k19.yaml --out traj.csv --smooth
# The comma2k19 example drive ($GEOREG_DATA/trajectory/comma2k19_example1, see its README):
# phone-grade IMU (device frame forward-right-down), CAN car speed, u-blox fixes, all on the
# logger's boot clock. Reference for `georeg trajectory evaluate`:
#   --ref $GEOREG_DATA/trajectory/comma2k19_example1/csv/reference_pose.csv --ref-format comma2k19
model: ins
data_root: ${GEOREG_DATA}
time_scale: device_boot
imu:
  file: trajectory/comma2k19_example1/csv/imu.csv
  columns: comma2k19_imu.yaml          # gyro_* are Android bias-corrected rates
  axes: frd
  gyro_noise_rad_per_sqrt_s: 1.0e-3    # phone MEMS: ~3.4 deg/sqrt(h)
  accel_noise_mps2_per_sqrt_hz: 0.05
  gyro_bias_walk_rad_per_s_sqrt_s: 1.0e-5
  accel_bias_walk_mps2_sqrt_s: 1.0e-3
  gyro_bias_sigma_rad_per_s: 0.01
  accel_bias_sigma_mps2: 0.3
odometer:
  file: trajectory/comma2k19_example1/csv/can_speed.csv
  columns: comma2k19_can.yaml
  sigma_mps: 0.05
  scale_sigma: 0.02                    # CAN speed is ~1 % off; estimated
  interval_s: 0.1                      # 83 Hz CAN averaged to 10 Hz updates
  nhc_sigma_mps: 0.1
  mount_sigma_rad: 0.09                # device pitched ~3-4 deg in the car; estimated
gnss:
  file: trajectory/comma2k19_example1/csv/gnss_ublox_fix.csv
  columns: comma2k19_gnss.yaml
  sigma_m: [1.0, 1.0, 2.0]
  lever_arm_m: [0.0, 0.0, 0.0]         # antenna near the device; estimated
  lever_arm_sigma_m: 0.5
  latency_s: auto                      # prior from the sensors: GNSS positions vs CAN speed
tests:
  alpha_global: 0.01
  alpha_local: 0.001
  power: 0.80
  snooping: true
  system_noise_inflation: 10
  # Variance components per sensor group over 20 s windows (OUT.variance.csv). Here they show
  # the u-blox errors are time-correlated (not white), so adaptation would refuse to shrink R.
  variance_components: {window_s: 20, adapt: false}
