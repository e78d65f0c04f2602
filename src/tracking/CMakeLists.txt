# The paper's tracker (Sec. 3.4): a KLD-sampling adaptive particle filter over the pose of the
# object cloud P^O (tracker.enabled).
# The filter's long runs (300-frame trajectories, gamma under a dent and its rigid control: 3/5
# of the suite's time, over a minute under qemu) are a ctest entry of their own (label long: the
# armhf preset, the 32-bit check, skips it; every other preset runs it).
set(gw_tracking_runs "*SE(3) trajectory*,*target rule on the same trajectory*,*gamma is higher under a dent*")
# The optional refinement's 600 frames (the trajectory with and without it): host preset only
# (label slow), as its figures do not depend on the target.
set(gw_tracking_refined "*refined estimate on the known rigid trajectory*")
gw_add_module(tracking
  SOURCES rng.cpp kld_bound.cpp bin_set.cpp alias_sampler.cpp depth_frame.cpp rotation_vector.cpp pose_refiner.cpp pose_particle_filter.cpp
          object_mask.cpp
  TESTS rng_test.cpp kld_bound_test.cpp rotation_vector_test.cpp bin_set_test.cpp alias_sampler_test.cpp running_stats_test.cpp
        pose_refiner_test.cpp pose_particle_filter_test.cpp object_mask_test.cpp
  DEPS gw_geometry
  TEST_ARGS "--test-case-exclude=${gw_tracking_runs},${gw_tracking_refined}")
gw_add_test_part(tracking_test tracking_runs_test "${gw_tracking_runs}" COST 95 LABELS long)
gw_add_test_part(tracking_test tracking_refined_test "${gw_tracking_refined}" LABELS slow)
gw_test_cost(tracking_test 60)
