family: tag36h11
tag_size: 0.03
tags:
  - id: 1
    position: [0, 0, 0]
    rotation: [1, 0, 0, 0, 1, 0, 0, 0, -1]
MA_T_FA:
  position: [0, 0, 0]
  unknown: 1
