# Pivotal test data, box family: box_14. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 12.000 kg, CoM (+0.000, +0.000, 0.500) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 1.00 m height);
#   size 0.30 x 0.40 x 1.00 m, floor friction 0.50, hand friction 0.60.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_14
object:
  size_m: [0.30, 0.40, 1.00]
  mass_kg: 12.0
  com_m: [0.000, 0.000, 0.500]
  pose: {x_m: 0.500, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.350 m; hands at x = 0.500 m
floor: {friction: 0.50}
grasp:
  height_m: 0.62               # 0.38 m below the top face
  friction: 0.60
