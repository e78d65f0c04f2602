# The composition root: the graspwatch executable (exceptions allowed here: CLI11 uses them).
add_executable(graspwatch
  main.cpp config_command.cpp bench_command.cpp demo_command.cpp
  sim_command.cpp replay_command.cpp
  evaluate_command.cpp report_command.cpp convert_command.cpp monitor_command.cpp
  run_command.cpp handsim_command.cpp sensors_command.cpp record_command.cpp
  service_command.cpp calibrate_command.cpp)
target_compile_options(graspwatch PRIVATE ${GW_WARNINGS})
target_compile_definitions(graspwatch PRIVATE GW_VERSION="${PROJECT_VERSION}")
target_link_libraries(graspwatch PRIVATE
  gw_host gw_app gw_config_yaml gw_config_store gw_sim gw_alloc_counter CLI11::CLI11 gw_recording gw_protocol
  gw_can_drivers gw_openni2 gw_usb gw_sd_notify gw_service gw_runtime gw_steady_clock)
gw_use_openni2_runtime(graspwatch)
# CLI11 2.1 (Debian) is header-only and defines its validators as globals in every translation
# unit that includes it: ~8 s of code generation per command file at -O2 -g, half the cost of
# building graspwatch. The files compile as unity batches, so CLI11 is compiled a few times, not
# twenty. (Each file still compiles alone: anonymous-namespace names must not clash across files.)
set_target_properties(graspwatch PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
if(GW_BUILD_TESTS)
  add_test(NAME run_sensor_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/run_sensor_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/run_sensor_test)
  gw_test_timeout(run_sensor_test 180)
  set_tests_properties(run_sensor_test PROPERTIES LABELS slow ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

if(GW_BUILD_TESTS)
  # graspwatch run / replay --joints can through the CLI, the bus output decoded by canmatrix.
  add_test(NAME run_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/run_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/run_cli_test)
  gw_test_timeout(run_cli_test 300)
  set_tests_properties(run_cli_test PROPERTIES LABELS slow)
  # graspwatch calibrate on simulated sessions with the marker board (issue #19): the truth
  # recovered (from the session, a .gwrec and through the OpenNI2 plugin), --write's edit and
  # .bak, every refused input. ~20 s on the host; slow: it renders five 40-frame sessions
  # (minutes under ASan or qemu-user, as session_cli_test).
  add_test(NAME calibrate_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/calibrate_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/calibrate_cli_test ${PROJECT_SOURCE_DIR})
  gw_test_timeout(calibrate_cli_test 600)
  set_tests_properties(calibrate_cli_test PROPERTIES LABELS slow ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  # graspwatch run's drift check (issue #19): a 90-frame session with the board, its rig offset by
  # 10 mm / 2 deg and right, run in real time (~3 s each), the bus decoded by graspwatch monitor.
  add_test(NAME drift_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/drift_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/drift_cli_test ${PROJECT_SOURCE_DIR})
  gw_test_timeout(drift_cli_test 300)
  set_tests_properties(drift_cli_test PROPERTIES LABELS slow ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  add_test(NAME service_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/service_cli_test.sh
           $<TARGET_FILE:graspwatch>)
  gw_test_timeout(service_cli_test 60)
endif()

# The session tools end to end through the CLI (sim, replay, convert, evaluate, report), and the
# evaluation suite (issue #3): 16 simulated sessions scored like the paper's Table 1. Defined
# here, after drivers/, because they need the graspwatch executable with gw_recording.
if(GW_BUILD_TESTS)
  add_test(NAME session_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/session_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/session_cli_test)
  # slow: the simulator renders 140 frames (minutes under ASan; the readers have their own ASan suites)
  gw_test_timeout(session_cli_test 300)
  set_tests_properties(session_cli_test PROPERTIES LABELS slow)
  # graspwatch sim's camera / object / hand options reach the written session (70 frames).
  add_test(NAME sim_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/sim_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/sim_cli_test)
  gw_test_timeout(sim_cli_test 120)
  # Inputs refused at once with a message and exit 2 (devices, FIFOs, folders, sizes, duplicates).
  add_test(NAME input_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/input_cli_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/input_cli_test)
  gw_test_timeout(input_cli_test 600)  # minutes under qemu-user (cross builds)
  # Its SIGTERM bound is one simulated frame's work: ~10x longer under ASan/UBSan.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set_property(TEST input_cli_test APPEND PROPERTY ENVIRONMENT GW_TEST_SANITIZED=1)
  endif()
  # The shipped configurations (board/*.yaml) are valid and are what they say (fast).
  add_test(NAME config_files_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/config_files_test.sh
           $<TARGET_FILE:graspwatch> ${PROJECT_SOURCE_DIR})
  gw_test_timeout(config_files_test 120)
  # graspwatch monitor on a checked-in candump log (fast).
  add_test(NAME monitor_cli_test COMMAND bash ${PROJECT_SOURCE_DIR}/tests/integration/monitor_test.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/monitor_cli_test)
  gw_test_timeout(monitor_cli_test 60)
  add_test(NAME suite_evaluation COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/suite.sh
           $<TARGET_FILE:graspwatch> ${CMAKE_BINARY_DIR}/suite)
  gw_test_timeout(suite_evaluation 1800)
  set_tests_properties(suite_evaluation PROPERTIES LABELS "slow;suite")
endif()
# Seconds on the host preset (or under emulation, the larger): the longest start first.
foreach(cost suite_evaluation:120 input_cli_test:110 sim_cli_test:45 session_cli_test:20 run_cli_test:13)
  string(REPLACE ":" ";" cost ${cost})
  gw_test_cost(${cost})
endforeach()
