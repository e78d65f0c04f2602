# graspwatch deployment configuration (board default). Every key is optional: an absent key
# keeps the built-in default shown here. Paths are relative to this file. Check a file with
# `graspwatch config --file FILE`; unknown keys and out-of-range values are errors.
# camera_T_base is the static rig (Eq. 3); the simulator and arm-pose input override it.
hand:
  urdf: hands/allegro_hand_v4_right.urdf
  fingertips: [link_15.0_tip, link_3.0_tip, link_7.0_tip, link_11.0_tip]
  palm: palm
  camera_T_base: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]  # row-major 4x4, camera <- hand base (Eq. 3)
camera:
  width: 640  # image width, px
  height: 480  # image height, px
  fx: 525  # focal length x, px
  fy: 525  # focal length y, px
  cx: 319.5  # principal point x, px
  cy: 239.5  # principal point y, px
  depth_scale: 1000  # raw depth units per metre
workspace:
  radius_factor: 2  # crop radius / min fingertip-palm distance
  leaf_fraction: 0.02  # voxel leaf / min fingertip-palm distance
  min_leaf: 5e-04  # m, floor on the voxel leaf
crop:
  border_px: 8  # px dropped at the image border
  veil_abs: 0.01  # m, neighbour depth jump marking a veil
  veil_rel: 0.015  # x z, relative veil threshold
  min_z: 0.2  # m, nearest valid reading
  max_z: 5  # m, farthest valid reading
hand_filter:
  margin: 0.008  # m beyond the hand's collision surface: the hand's points
  bone_radius: 0.01  # m, bone capsules for a URDF without collision geometry
table:
  iterations: 100  # RANSAC iterations
  threshold: 0.01  # m, RANSAC inlier distance
  seed: 1  # RANSAC seed (deterministic)
  min_inliers: 50  # fewest inliers for a plane
  confidence: 0.999  # adaptive RANSAC stop probability (0 = all iterations)
  max_score_points: 2048  # RANSAC scores hypotheses on this many points (0 = all)
  min_fraction: 0.15  # fraction of the crop a table must hold
  reuse_frames: 10  # frames the fitted table is reused (cut in the crop); 0 = fit each frame
  keep_above: 0.004  # m, extra band above the table removed
segmenter:
  tolerance: 0.006  # m, linking distance (floor)
  leaf_factor: 2.5  # linking distance >= this x voxel leaf
  min_points: 30  # fewest points of an object
  min_cluster: 10  # smallest cluster merged into the object
  touch_distance: 0.03  # m, a cluster this close to a hand link touches it
  max_seed_distance: 0.15  # m, seed point to hand centroid
  kind: euclidean  # object segmentation: euclidean (clusters + hand-link touch merge) or supervoxel (VCCS, merge connected)
  seed_resolution: 0.015  # m, supervoxel seed grid R_seed (at least the voxel leaf)
  colour_weight: 0.2  # supervoxel distance weight of the colour term
  spatial_weight: 0.4  # supervoxel distance weight of the spatial term
  normal_weight: 1  # supervoxel distance weight of the normal term
  min_seed_support: 0.1  # a seed needs this fraction of a flat disc's voxels within R_seed/2
  max_iterations: 8  # supervoxel expansion rounds at most
  owner_keep: 0.5  # a voxel's last owner scores this x its distance (hysteresis, (0, 1])
  bridge_hand: true  # supervoxels touching one hand component are connected
curvature:
  radius: 0.025  # m, PCA neighbourhood radius r
  query_leaf_factor: 3  # curvature at a voxel grid of this x leaf over P^O (1 = every point)
  min_neighbors: 8  # fewest neighbours for a curvature
signature:
  bins: 32  # histogram bins
  c_min: 0  # curvature of the first bin's lower edge
  c_max: 0.1  # curvature of the last bin's upper edge
  polynomial: true  # fit a polynomial (paper) instead of raw bins
  poly_degree: 4  # polynomial degree
  cumulative: false  # use the cumulative histogram
delta:
  delta: 0.03  # delta-modulation step
  alpha: 8  # delta-modulation sampling interval
  grid_offset: 0.5  # staircase grid phase in [0,1)
detector:
  reference_frames: 20  # frames averaged into the reference at t0
  sigma_k: 4  # noise threshold = mean + k sigma
  min_threshold: 0.05  # floor of the bit-difference threshold
  smoothing: 3  # odd temporal median window, frames
  phases: 4  # delta-modulation level grids pooled
  reference_until_contact: true  # reference follows the signature until fingertip contact (t0)
  shape: true  # whole-object shape channel (thickness of P^O along its normal axis) next to the histogram
  shape_sigma_k: 8  # shape pulse when the thickness is this many calibrated sigma from t0
fsm:
  hold_frames: 2  # consecutive pulses from on-hold to deformed
  requires_contact: true  # deformation pulses count only after fingertip contact
  ends_at_contact_loss: true  # no deformation pulses after the grasp lost contact
  release_frames: 0  # frames without pulse to release (0 = latch)
contact:
  touch_gap: 0.003  # m, fingertip sphere to object hull gap that counts as touching
  fallback_radius: 0.012  # m, fingertip radius if the URDF has no tip sphere
  touch_frames: 2  # consecutive touching frames that latch contact
  indent_depth: 0.003  # m, a fingertip this far past the object's surface remembered before contact is a deformation pulse (0 = off)
plate:
  bend: 0.003  # m, a plate-like object bent this far at its ends since contact is a deformation pulse; replaces the shape channel for plates (0 = off)
deformation:
  threshold_mm: 3  # mm, the seen surface (rigid motion out) or a fingertip moved this far past where the surface was before contact is a deformation pulse
  signature_pulses: false  # the appearance channels (histogram signature, shape, plate bend) pulse the FSM too (false: reported only)
displacement:
  cell: 0.005  # m, cell edge of the displacement channel's surface (0.002..0.02)
  hand_margin: 0.01  # m beyond the hand's links where the surface is not compared (hidden or cut by a finger)
evaluation:
  contact_on: 0.02  # I/O above this: in contact
  contact_off: 0.005  # I/O below this after contact: lost
  lost_frames: 2  # frames below contact_off to report loss
  fall_distance: 0.05  # m, object-hand distance for a fall
  fall_missing_frames: 1  # frames without object after loss -> fell
  tracking_lost_frames: 3  # frames without object
  rearm_frames: 30  # frames with the hand opened and off the object that end a grasp and re-arm its events (0 = never)
  release_distance: 7e-04  # m a fingertip stopped by the object moves on in 3 frames that tells it lost the object (0 = off)
capacity:
  max_crop_points: 120000  # points in the workspace sphere
  max_voxels: 60000  # voxels of the scene
  max_object_points: 10000  # points of the object
  max_surface_cells: 4096  # cells of the displacement channel's surface
sensor:
  stall_ms: 200  # ms without a depth frame: heartbeat sensor-stalled bit; an OpenNI2 sensor's streams stopped, USB device reset, streams reopened (20..10000)
tracker:
  enabled: false  # run the KLD particle filter on P^O (gamma, Gamma, pose; tracking-lost when its likelihood collapses)
  max_particles: 500  # particle pool size, the cap on gamma(t)
  min_particles: 50  # fewest particles drawn per frame
  epsilon: 0.2  # KLD error bound (Fox's epsilon), (0, 1)
  z_mode: fox  # KLD z: fox (upper normal quantile, the paper) or pcl (the normal CDF, as PCL 1.13)
  reference_points: 256  # points of P^O kept as the tracked reference
  process_noise_position_m: 0.001  # m per frame, motion model noise per axis
  process_noise_rotation_rad: 0.008  # rad per frame, motion model noise per axis
  lost_frames: 10  # frames in a row without inliers that lose the track
  replace_target: true  # the paper's rule: the target becomes P^O(t-1) when gamma(t) > Gamma(t-1)
  gamma_pulses: false  # gamma(t) > Gamma(t-1) pulses the FSM as a deformation channel (false: reported only)
  tracking_inlier_fraction: 0.8  # below this share of reference points explained the motion noise doubles per frame, [0, 1]
  max_noise_scale: 16  # largest factor on the motion noise while the object is not explained (a slip), [1, 1000]; 1 = fixed
  refine_iterations: 0  # Gauss-Newton steps aligning the estimate to the frame's surface, [0, 20]; 0 = the paper's particle mean
calibration:
  check_hz: 0  # marker-board drift checks per second in graspwatch run (0 = off, at most 1; needs run --board or the session's board)
  max_drift_mm: 5  # mm the board's camera_T_base may depart from the rig before the calibration-drift bit and event (0.5..1000)
  max_drift_deg: 1  # degrees it may turn away from the rig before the calibration-drift bit and event (0.05..90)
