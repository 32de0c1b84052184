# A straight 20 cm push at 2 cm/s through the centre of pressure of the ice-tea box, moved by the ellipsoidal model
# (the controller's own model). Units: metres, seconds, degrees where the field says _deg.
object: ice-tea
initial_pose: {x_m: 0.60, y_m: 0.0, yaw_deg: 0.0}
truth: ellipsoid
seed: 1
duration_s: 11.0
dt_s: 0.001
finger:
  radius_m: 0.01
  height_m: 0.05
  start_m: [0.54, 0.0]          # 5 mm from the -x face (0.60 - 0.045 - 0.010)
path:
  - {to_m: [0.745, 0.0], speed_mps: 0.02}   # 20 cm of pushing after touching
