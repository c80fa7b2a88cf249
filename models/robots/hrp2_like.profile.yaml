# Robot profile of hrp2_like.urdf: what the controllers and the servos need beyond the
# URDF's frames (models/robots/README.md, "Robot profiles"). Joint names are the URDF's.
version: 1
# The whole-body IK's nominal posture, which it starts from and is pulled towards: HRP-2's
# half-sitting (HS: hip -26, knee 50, ankle -24 deg) with the chest pitched 0.3 rad and
# the arms forward. A joint not listed: 0. Radians, as in the URDF.
nominal_posture_rad:
  RLEG_JOINT2: -0.454
  RLEG_JOINT3: 0.873
  RLEG_JOINT4: -0.419
  LLEG_JOINT2: -0.454
  LLEG_JOINT3: 0.873
  LLEG_JOINT4: -0.419
  CHEST_JOINT1: 0.3
  RARM_JOINT0: -0.8
  RARM_JOINT3: -0.6
  LARM_JOINT0: -0.8
  LARM_JOINT3: -0.6
# Position servos stiff enough that the 58 kg robot holds its posture within ~1 mrad under
# its own weight (the ankle carries ~M g 0.05 m = 30 N m): legs 1e4 N m/rad; the trunk
# 5e3; arms 6e3 (the default here), so that the 25 N grip and part of the box's weight
# deflect a stretched arm (lever ~0.5 m) by under 2 mm at the palm; neck and fingers 100.
# Damping kd = 0.03 s x kp, overdamped for the light links and near-critical for the
# whole-body ankle and hip modes (I ~ 30-40 kg m^2).
servo_gains:
  default_kp_Nm_per_rad: 6000
  kd_per_kp_s: 0.03
  groups:
    - name: legs
      kp_Nm_per_rad: 10000
      joints: [RLEG_JOINT0, RLEG_JOINT1, RLEG_JOINT2, RLEG_JOINT3, RLEG_JOINT4, RLEG_JOINT5,
               LLEG_JOINT0, LLEG_JOINT1, LLEG_JOINT2, LLEG_JOINT3, LLEG_JOINT4, LLEG_JOINT5]
    - name: trunk
      kp_Nm_per_rad: 5000
      joints: [CHEST_JOINT0, CHEST_JOINT1]
    - name: neck and fingers
      kp_Nm_per_rad: 100
      joints: [HEAD_JOINT0, HEAD_JOINT1, RHAND_JOINT0, LHAND_JOINT0]
