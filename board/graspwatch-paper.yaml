# The paper's own segmentation and tracking (Mateo, Gil, Torres 2016, Sec. 3.3-3.4) on top of
# the defaults: P^O from VCCS supervoxels (the seed supervoxel nearest the hand centroid, merged
# with those connected to it) and the KLD-adaptive particle filter tracking it (gamma(t),
# Gamma(t), the pose). Every other key keeps its built-in default (board/graspwatch.yaml lists
# them). `graspwatch bench -c board/graspwatch-paper.yaml`; on the emulated board
# `scripts/board.sh --icount --config board/graspwatch-paper.yaml`.
segmenter:
  kind: supervoxel
tracker:
  enabled: true
