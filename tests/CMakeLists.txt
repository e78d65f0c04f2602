add_subdirectory(sim)
# Cross-module: the pipeline on simulated sequences (renders ~3 x 250 frames).
gw_add_test(pipeline_sim_test SOURCES integration/pipeline_sim_test.cpp DEPS gw_app gw_sim TIMEOUT 900)
