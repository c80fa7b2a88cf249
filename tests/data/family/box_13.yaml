# Pivotal test data, box family: box_13. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 11.000 kg, CoM (+0.020, +0.030, 0.475) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.95 m height);
#   size 0.30 x 0.40 x 0.95 m, floor friction 0.80, hand friction 0.70.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_13
object:
  size_m: [0.30, 0.40, 0.95]
  mass_kg: 11.0
  com_m: [0.020, 0.030, 0.475]
  pose: {x_m: 0.460, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.310 m; hands at x = 0.460 m
floor: {friction: 0.80}
grasp:
  height_m: 0.62               # 0.33 m below the top face
  friction: 0.70
