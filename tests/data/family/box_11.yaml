# Pivotal test data, box family: box_11. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 7.000 kg, CoM (+0.000, +0.000, 0.375) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.75 m height);
#   size 0.20 x 0.35 x 0.75 m, floor friction 0.70, hand friction 0.80.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_11
object:
  size_m: [0.20, 0.35, 0.75]
  mass_kg: 7.0
  com_m: [0.000, 0.000, 0.375]
  pose: {x_m: 0.420, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.320 m; hands at x = 0.420 m
floor: {friction: 0.70}
grasp:
  height_m: 0.62               # 0.13 m below the top face
  friction: 0.80
