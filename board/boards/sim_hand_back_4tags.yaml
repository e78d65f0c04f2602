# The simulator's marker board (graspwatch sim --board): the four tags of hand_base_4tags.yaml
# (tag36h11, 40 mm, centres on a 70 mm square) on a plate across the back of the simulated
# hand, facing the camera. The hand base frame FA is the simulated hand's base link (Allegro:
# palm, x toward the fingers, z out of the back of the hand). The plate's centre is at
# FA (-0.10, 0, 0.05): 100 mm from the palm toward the wrist (clear of the fingers) and 50 mm
# out of the back; its x along FA's x, its z (into the plate, AprilTag's tag frame) along FA's
# -z, so its y along FA's -y.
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
# FA in MA: p_MA = R p_FA + t (R = diag(1, -1, -1), its own inverse), t = -R (-0.10, 0, 0.05).
MA_T_FA:
  position: [0.10, 0.0, 0.05]
  rotation: [1, 0, 0,
             0, -1, 0,
             0, 0, -1]
