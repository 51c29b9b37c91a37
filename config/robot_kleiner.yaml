# Kleiner 2006 rescue robot: skid-steer base, IMU, URG laser, HF reader under the robot and a
# tag dropper with 100 tags; no UHF. Pick the odometry noise level of Kleiner's Fig. 3 runs with
# noise_level: clean | low | medium | high | bad (docs/simulation.md lists their drift).
# Use: rfidslam simulate --generate 589 --coverage --robot config/robot_kleiner.yaml --out run/
preset: kleiner
noise_level: high
hf:
  antenna_size_m: [0.2, 0.3]   # along, across the heading [m]
dropper:
  magazine: 100
