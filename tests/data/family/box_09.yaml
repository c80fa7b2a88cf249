# Pivotal test data, box family: box_09. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 5.000 kg, CoM (+0.000, -0.040, 0.450) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.90 m height);
#   size 0.20 x 0.30 x 0.90 m, floor friction 0.80, hand friction 0.60.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_09
object:
  size_m: [0.20, 0.30, 0.90]
  mass_kg: 5.0
  com_m: [0.000, -0.040, 0.450]
  pose: {x_m: 0.450, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.350 m; hands at x = 0.450 m
floor: {friction: 0.80}
grasp:
  height_m: 0.62               # 0.28 m below the top face
  friction: 0.60
