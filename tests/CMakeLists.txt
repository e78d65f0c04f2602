add_subdirectory(fuzz)
# Cross-module: the pipeline on simulated sequences (renders ~3 x 250 frames).
# Labelled slow: ~20 s on the host preset, but > 10 min under ASan (the renderer), so the asan
# test preset skips it; the pipeline's own 1000-frame test runs under ASan instead.
gw_add_test(pipeline_sim_test SOURCES integration/pipeline_sim_test.cpp DEPS gw_app gw_sim TIMEOUT 600)
if(GW_BUILD_TESTS)
  set_tests_properties(pipeline_sim_test PROPERTIES LABELS slow)
endif()

