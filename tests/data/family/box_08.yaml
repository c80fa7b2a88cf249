# Pivotal test data, box family: box_08. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 3.500 kg, CoM (-0.010, -0.020, 0.230) m in the object frame
#   (origin at the centre of the bottom face; z = 0.35 of the 0.65 m height);
#   size 0.40 x 0.40 x 0.65 m, floor friction 0.45, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 1), the robot does not fall; object displacement (0.1014, -0.0121) m
#   against the plan's (0.1035, -0.0136) m; floor normal force (fo_fz) 0.0 to
#   50.4 N over the pivot sequence; 2901 samples at 200 Hz; 9.5 s wall.
#   Exit 1: the pivot vertex drifts 26.7 mm in its step (limit 1 mm) and the floor
#   friction at the object saturates (mu f_n - |f_t| = 0), as on the paper scenario.
#   The hands lift the box off the floor (fo_fz = 0, up to 3.5 mm) for 256 samples
#   between t = 4.23 and 10.45 s (steps 4-6 carry it: the tracking-mode grip).
version: 1
name: family-box_08
object:
  size_m: [0.40, 0.40, 0.65]
  mass_kg: 3.5
  com_m: [-0.010, -0.020, 0.230]
  pose: {x_m: 0.490, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.290 m (paper: 0.35 m); hands at x = 0.490 m
floor: {friction: 0.45}
grasp:
  height_m: 0.55               # 0.10 m below the top face
  # force_N raised from the paper's 25 N: in tracking mode the hands carry up to the
  # whole weight (steps 4-6), 34.3 N, against a friction capacity 2 mu f_n; the grip
  # dips to ~0.7 of its set value in the sequence, so f_n = 0.75 M g / mu, rounded up to 5 N
  # (2 x 1.0 x 0.7 x 30 N = 42 N >= 34.3 N).
  impedance: {force_N: 30.0}
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
