# The main job as a scenario: the controller pushes the ice-tea box from fig. 5.8(b)'s start to the thesis' goal,
# on the exact limit surface with the simulator's default sensors (noise, 50 ms camera latency, calibration offset,
# dropped frames, outliers) and one poke mid-push. The finger waits behind the box; the controller chooses the face.
object: ice-tea
initial_pose: {x_m: 0.96, y_m: -0.28, yaw_deg: 0.0}
truth: exact
seed: 4
duration_s: 40.0
finger:
  radius_m: 0.01
  height_m: 0.03
  start_m: [1.06, -0.36]
controlled: true
goal: {x_m: 0.70, y_m: -0.12, yaw_deg: 0.0}
perturbations:
  - {t_s: 8.0, kind: displace, dx_m: 0.004, dy_m: -0.004, dyaw_deg: 3.0}
