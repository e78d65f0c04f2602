family: tagStandard41h12
tag_size: 0.0525
tags:
  - {id: 2114, position: [0, 0, 0], rotation: [0.8660254, -0.5, 0, 0.5, 0.8660254, 0, 0, 0, 1]}
MA_T_FA: {position: [0.1, -0.02, 0.3], rpy_deg: [90, 0, -45]}
