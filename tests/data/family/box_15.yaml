# Pivotal test data, box family: box_15. A simulated box with known truth, for the
# closed loop over the range of objects and placements a user brings (issue 26), run with
# the default controllers: the hand-force balance on, the grip the preflight derives.
# TRUTH: mass 2.000 kg, CoM (+0.030, -0.030, 0.325) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.65 m height);
#   size 0.20 x 0.30 x 0.65 m, floor friction 0.90, hand friction 0.60.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
version: 1
name: family-box_15
object:
  size_m: [0.20, 0.30, 0.65]
  mass_kg: 2.0
  com_m: [0.030, -0.030, 0.325]
  pose: {x_m: 0.520, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.420 m; hands at x = 0.520 m
floor: {friction: 0.90}
grasp:
  height_m: 0.55               # 0.10 m below the top face
  friction: 0.60
