# Marker board on the hand base (paper Eq. 3: C_T_f = C_T_MA · MA_T_FA · FA_T_f).
# Four tag36h11 tags, 40 mm (outer edge of the black border), centres on a 70 mm square, printed
# on a flat plate. Board frame MA: origin at the plate's centre, x right and y down as printed,
# z into the plate (AprilTag's tag frame). Read by drivers/markerboard/board_yaml.h.
family: tag36h11
tag_size: 0.040
tags:
  - id: 0
    position: [-0.035, -0.035, 0.0]
  - id: 1
    position: [0.035, -0.035, 0.0]
  - id: 2
    position: [0.035, 0.035, 0.0]
  - id: 3
    position: [-0.035, 0.035, 0.0]
    rpy_deg: [0, 0, 0]
# The hand base (forearm) frame FA in MA: the plate is screwed 50 mm below the base's origin and
# 20 mm behind it, base axes turned 90 deg about MA's x (base z up = -y of the plate).
MA_T_FA:
  position: [0.0, 0.05, 0.02]
  rotation: [1, 0, 0,
             0, 0, -1,
             0, 1, 0]
