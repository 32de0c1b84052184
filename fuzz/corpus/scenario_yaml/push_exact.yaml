# The same push, 1/4 of the face off centre, on the exact limit surface with what the model does not know:
# a centre of mass 5 mm off, a stickier patch of table, and a finger less grippy than the catalog says.
object: ice-tea
initial_pose: {x_m: 0.60, y_m: 0.0, yaw_deg: 0.0}
truth: exact
seed: 2
duration_s: 6.0
finger:
  radius_m: 0.01
  height_m: 0.05
  start_m: [0.54, 0.0225]
path:
  - {to_m: [0.64, 0.0225], speed_mps: 0.02}
exact:
  cells_per_axis: 32
  com_offset_m: [0.005, 0.0]
  mu_finger: {static: 0.6, kinetic: 0.5}
  patches:
    - polygon_m: [[0.60, 0.0], [0.90, 0.0], [0.90, 0.30], [0.60, 0.30]]
      mu_table: {static: 0.40, kinetic: 0.36}
sensors:
  camera: {fps: 15, latency_s: 0.05, drop_probability: 0.05}
perturbations:
  - {t_s: 3.0, kind: displace, dx_m: 0.0, dy_m: 0.003, dyaw_deg: 2.0}
