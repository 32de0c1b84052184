object: {name: book, shape: box, dimensions_m: [0.24, 0.17, 0.04], mass_kg: 0.8, mu_table: {static: 0.35, kinetic: 0.30}, mu_finger: {static: 0.7, kinetic: 0.6}}
initial_pose: {x_m: 0.60, y_m: 0.0, yaw_deg: 10.0}
truth: exact
seed: 7
duration_s: 5.0
dt_s: 0.001
finger: {radius_m: 0.01, time_constant_s: 0.02, max_speed_mps: 0.5, height_m: 0.02, start_m: [0.46, 0.0]}
path:
  - {to_m: [0.60, 0.0], speed_mps: 0.02}
sensors:
  force: {rate_hz: 100, noise_std_N: 0.03, bias_N: [0.0, 0.0, 0.0], scale_error: 0.01, saturation_N: 20}
  finger: {rate_hz: 100, position_std_m: 0.0005, velocity_std_mps: 0.001}
  camera: {fps: 15, xy_std_m: 0.0005, yaw_std_deg: 0.3, latency_s: 0.05, drop_probability: 0.05, outlier_probability: 0.01, outlier_xy_m: 0.05, outlier_yaw_deg: 10, calibration_offset: {x_m: 0.001, y_m: 0, yaw_deg: 0.2}}
perturbations:
  - {t_s: 1.0, kind: displace, dx_m: 0.01, dy_m: 0.0, dyaw_deg: 5}
  - {at_progress: 0.5, kind: force, f_N: [0.2, 0.0], duration_s: 0.5}
quasi_static: {breakaway_length_m: 0.001, external_force_damping_Nspm: 5}
exact: {cells_per_axis: 16, com_offset_m: [0.0, 0.01], mu_finger: {static: 0.7, kinetic: 0.6}, patches: [{polygon_m: [[-0.1, -0.1], [0.0, -0.1], [0.0, 0.1], [-0.1, 0.1]], mu_table: {static: 0.5, kinetic: 0.4}}]}
mujoco: {timestep_s: 0.002, support_points_per_axis: 4, friction: kinetic, solver_iterations: 50}
