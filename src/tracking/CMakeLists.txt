# The paper's tracker (Sec. 3.4): a KLD-sampling adaptive particle filter over the pose of the
# object cloud P^O (tracker.enabled).
gw_add_module(tracking
  SOURCES rng.cpp kld_bound.cpp bin_set.cpp alias_sampler.cpp pose_particle_filter.cpp object_mask.cpp
  TESTS rng_test.cpp kld_bound_test.cpp bin_set_test.cpp alias_sampler_test.cpp running_stats_test.cpp
        pose_particle_filter_test.cpp object_mask_test.cpp
  DEPS gw_geometry)
gw_test_cost(tracking_test 95)
