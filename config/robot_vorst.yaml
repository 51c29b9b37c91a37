# Vorst 2010 inventory robot: UHF reader with 4 antennas (two pairs spanning 90 deg), laser,
# odometry calibrated to Vorst's 1.27 m mean residual error; no HF, no IMU.
# Lower power (e.g. power_dbm: 18 for -12 dB) shrinks the read range (docs/simulation.md).
# Use: rfidslam simulate --generate 195 --shelves --robot config/robot_vorst.yaml --out run/
preset: vorst
uhf:
  power_dbm: 30
  rate_hz: 4
