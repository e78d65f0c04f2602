# A larger simulated board for a camera 1 m or more away (graspwatch sim --board): four
# tag36h11 tags of 70 mm, centres on a 110 mm square, on a plate over the wrist/forearm end of
# the simulated hand, facing the camera. Frames as sim_hand_back_4tags.yaml: the plate's centre
# at FA (-0.16, 0, 0.05), 160 mm from the palm toward the wrist and 50 mm out of the back; its x
# along FA's x, its z (into the plate) along FA's -z, its y along FA's -y.
family: tag36h11
tag_size: 0.070
tags:
  - id: 0
    position: [-0.055, -0.055, 0.0]
  - id: 1
    position: [0.055, -0.055, 0.0]
  - id: 2
    position: [0.055, 0.055, 0.0]
  - id: 3
    position: [-0.055, 0.055, 0.0]
# FA in MA: p_MA = R p_FA + t (R = diag(1, -1, -1), its own inverse), t = -R (-0.16, 0, 0.05).
MA_T_FA:
  position: [0.16, 0.0, 0.05]
  rotation: [1, 0, 0,
             0, -1, 0,
             0, 0, -1]
