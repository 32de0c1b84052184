# A 5 cm push 1/10 of the face off centre on the coffee box, moved by MuJoCo rigid-body physics.
object: coffee
initial_pose: {x_m: 0.55, y_m: -0.10, yaw_deg: 0.0}
truth: mujoco
seed: 3
duration_s: 3.0
finger:
  radius_m: 0.01
  height_m: 0.04
  start_m: [0.505, -0.0907]
path:
  - {to_m: [0.56, -0.0907], speed_mps: 0.02}
perturbations:
  - {t_s: 2.0, kind: force, f_N: [0.0, 3.0], duration_s: 0.1}
