add_subdirectory(sim)
add_subdirectory(fuzz)
# Cross-module: the pipeline on simulated sequences (renders ~3 x 250 frames).
# Labelled slow: ~20 s on the host preset, but > 10 min under ASan (the renderer), so the asan
# test preset skips it; the pipeline's own 1000-frame test runs under ASan instead.
gw_add_test(pipeline_sim_test SOURCES integration/pipeline_sim_test.cpp DEPS gw_app gw_sim TIMEOUT 600)
set_tests_properties(pipeline_sim_test PROPERTIES LABELS slow)

# The session tools end to end through the CLI (sim, replay, convert, evaluate, report).
if(TARGET gw_recording)
  add_test(NAME session_cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/session_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/session_cli_test)
  set_tests_properties(session_cli_test PROPERTIES TIMEOUT 300)
  # The evaluation suite (issue #3): 16 simulated sessions scored like the paper's Table 1.
  add_test(NAME suite_evaluation COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/suite.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/suite)
  set_tests_properties(suite_evaluation PROPERTIES TIMEOUT 1800 LABELS "slow;suite")
endif()
