family: tag36h11
tag_size: 0.03
tags:
  - {id: 4, position: [0, 0, 0]}
  - {id: 4, position: [0.05, 0, 0]}
MA_T_FA: {position: [0, 0, 0]}
