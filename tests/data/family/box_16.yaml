# Pivotal test data, box family: box_16. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 6.500 kg, CoM (+0.000, +0.040, 0.350) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.70 m height);
#   size 0.25 x 0.35 x 0.70 m, floor friction 1.00, hand friction 0.80.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_16
object:
  size_m: [0.25, 0.35, 0.70]
  mass_kg: 6.5
  com_m: [0.000, 0.040, 0.350]
  pose: {x_m: 0.490, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.365 m; hands at x = 0.490 m
floor: {friction: 1.00}
grasp:
  height_m: 0.60               # 0.10 m below the top face
  friction: 0.80
