# Every field of a simulated robot, at the values of the "default" preset (every sensor,
# drops HF tags, medium odometry noise). Units are in the names; angles in radians. Any key
# left out keeps the preset's value; unknown keys are errors. Sources: docs/simulation.md.
# Use: rfidslam simulate --generate 263 --robot config/robot_default.yaml --out run/
preset: default
name: "default"
drive:
  track_width_m: 0.4
  wheelbase_m: 0.3
  radius_m: 0.25
  max_speed_m_s: 0.5
  max_turn_rate_rad_s: 1
  max_accel_m_s2: 0.5
  max_turn_accel_rad_s2: 3
controller:
  lookahead_m: 0.35
  goal_tolerance_m: 0.15
  turn_in_place_rad: 1.0471975511965976
  heading_gain: 2
  stuck_timeout_s: 1.5
  recovery_s: 1.5
encoders:
  ticks_per_metre: 2000
  rate_hz: 50
  noise:
    scale_sigma: 0.008
    track_sigma: 0.03
    wheel_sigma_m: 0.008
    turn_sigma_rad: 0.03
slip:
  time_fraction: 0.5
  mean_episode_s: 0.8
  min_loss: 0.5
  max_loss: 0.95
  wheel_spread: 0.3
  correlation_s: 0.3
  spin_up: 0.5
  stuck_grip_max: 0.8
  firm_jitter_m_s: 0.002
  firm_jitter_share: 0.01
  turn_scrub_share: 0.05
imu:
  enabled: true
  rate_hz: 50
  yaw_noise_rad: 0.0017453292519943296
  rate_noise_rad_s: 0.008726646259971648
  offset_sigma_rad: 0.017453292519943295
  offset_tau_s: 300
  bias_sigma_rad_s: 0
  bias_walk_rad_s_sqrt_s: 0
laser:
  enabled: true
  rate_hz: 10
  fov_rad: 4.1887902047863905
  beams: 682
  max_range_m: 4
  min_range_m: 0.02
  sigma_near_m: 0.01
  sigma_relative: 0.01
  dropout_p: 0.002
  T_robot_laser: [0.15, 0, 0]
hf:
  enabled: true
  rate_hz: 5
  antenna_size_m: [0.2, 0.3]
  T_robot_antenna: [0, 0, 0]
  read_p: 0.95
dropper:
  enabled: true
  magazine: 100
  check_every_m: 0.25
  base_p: 0.12
  density_radius_m: 2.5
  density_scale: 0.5
  min_spacing_m: 1
  side_range_m: 1.5
  open_weight: 0.15
  T_robot_dropper: [-0.2, 0, 0]
uhf:
  enabled: true
  rate_hz: 4
  power_dbm: 30
  antennas: [[0.15, 0.15, 0.7853981633974483], [-0.15, 0.15, 2.356194490192345], [0.15, -0.15, -0.7853981633974483], [-0.15, -0.15, -2.356194490192345]]
  model:
    reference_power_dbm: 30
    main_range_m: 4.1
    cardioid_a: 0.304
    p_max: 1
    tail_range_m: 9.69
    tail_p: 0.929
    tail_cos_exponent: 4.87
    back_range_m: 1.25
    back_p: 0.494
    max_range_m: 10
    path_loss_exponent: 2.8
    edge_db: 0.1
    fading_sigma_db: 4
    fading_correlation_m: 0.15
    shadowing_sigma_db: 8
    shadowing_correlation_m: 3
    wall_loss_db: 14
    facing_loss_db: 20
    mounting_loss_db: 25
    mounting_sigma_db: 12
    reflection_p: 0.02
    reflection_range_m: 5
    rounds: 5
