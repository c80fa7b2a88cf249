# Pivotal test data, box family: box_10. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 6.000 kg, CoM (+0.040, +0.000, 0.500) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 1.00 m height);
#   size 0.25 x 0.40 x 1.00 m, floor friction 0.90, hand friction 1.00.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_10
object:
  size_m: [0.25, 0.40, 1.00]
  mass_kg: 6.0
  com_m: [0.040, 0.000, 0.500]
  pose: {x_m: 0.475, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.350 m; hands at x = 0.475 m
floor: {friction: 0.90}
grasp:
  height_m: 0.62               # 0.38 m below the top face
  friction: 1.00
