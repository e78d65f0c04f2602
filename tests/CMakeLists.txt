add_subdirectory(fuzz)
# Cross-module: the pipeline on simulated sequences (renders ~3 x 250 frames).
# Labelled slow: ~20 s on the host preset, but > 10 min under ASan (the renderer), so the asan
# test preset skips it; the pipeline's own 1000-frame test runs under ASan instead.
if(GW_BUILD_SLOW_TESTS)
  gw_add_test(pipeline_sim_test SOURCES integration/pipeline_sim_test.cpp DEPS gw_app gw_sim TIMEOUT 600 LABELS slow COST 100)
endif()


# The run loop (runtime/) driven by the host's frame sources: simulated hand and sensor on a
# loopback bus. Three cases replay whole rendered grasps (1-2 min each under ASan or qemu-user,
# the renderer): they run as run_loop_sim_test, labelled slow (host preset only); run_loop_test
# runs the rest (grasp_cycle_test covers the re-arm rule under ASan).
set(run_loop_sim_cases "run_loop: simulated grasp*,run_loop + ServiceChannel: maintenance is refused*,run_loop + ServiceChannel: the brick slips out*")
gw_add_test(run_loop_test SOURCES integration/run_loop_test.cpp
            DEPS gw_host gw_can_drivers gw_service gw_config_store
            ARGS "--test-case-exclude=${run_loop_sim_cases}")
gw_add_test_part(run_loop_test run_loop_sim_test "${run_loop_sim_cases}" LABELS slow)

# The run loop and its frame watchdog on the OpenNI2 plugin for real (a commanded stall, an
# injected reset): renders a 140-frame session first (~5 s; minutes under ASan), so slow.
if(GW_BUILD_SLOW_TESTS)
  gw_add_test(run_loop_openni2_test SOURCES integration/run_loop_openni2_test.cpp
              DEPS gw_host gw_openni2 gw_can_drivers gw_steady_clock PkgConfig::OPENNI2)
  # End to end: simulated session -> plugin -> openni::Recorder -> .oni -> OpenNi2Source -> the
  # pipeline (renders a 60-frame session: minutes under ASan, like pipeline_sim_test).
  gw_add_test(openni2_e2e_test SOURCES integration/openni2_e2e_test.cpp
              DEPS gw_host gw_openni2 PkgConfig::OPENNI2)
endif()
if(GW_BUILD_TESTS AND GW_BUILD_SLOW_TESTS)
  foreach(t run_loop_openni2_test openni2_e2e_test)
    gw_use_openni2_runtime(${t})
    # OpenNI2 unloads its drivers with allocations of theirs live (drivers/openni2/CMakeLists.txt).
    gw_test_timeout(${t} 300)
    set_tests_properties(${t} PROPERTIES LABELS slow ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/drivers)
  endforeach()
endif()

# The tracker's benchmark (a program printing µs per Update on the tracker tests' box scene, not
# a test): build/<preset>/bin/tracker_bench [key=value ...].
if(GW_BUILD_TESTS)
  add_executable(tracker_bench bench/tracker_bench.cpp)
  target_compile_options(tracker_bench PRIVATE ${GW_WARNINGS} -Wno-conversion)
  target_include_directories(tracker_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(tracker_bench PRIVATE gw_tracking gw_alloc_counter)
endif()

# The marker board end to end: tags with their family's real bits rendered by the simulator,
# detected by libapriltag (drivers/markerboard/apriltag_detector.h), camera_T_board estimated
# (calibration/board_pose.h) and compared with the pose they were rendered at.
gw_add_test(marker_board_sim_test SOURCES integration/marker_board_sim_test.cpp
            DEPS gw_apriltag gw_sim gw_calibration gw_board_yaml)

# The marker board's drift check in the run loop (issue #19): a 300-frame session simulated with
# the board (~20 s of rendering; minutes under ASan), run with the rig off by 10 mm / 2 deg and
# right; the frame path's allocations with the check on. Slow.
if(GW_BUILD_SLOW_TESTS)
  gw_add_test(drift_check_test SOURCES integration/drift_check_test.cpp DEPS gw_host gw_can_drivers TIMEOUT 600 LABELS slow)
endif()

# The soak (issue #18): the run loop and the pipeline on a simulated clock for GW_SOAK_FRAMES
# frames (default 30 000: ~17 min of simulated time), three simulated sessions cycled with
# stalls, stale and refused joints, CAN error frames and a full bus injected between them;
# scripts/soak.sh 2600000 is the 24 h run. Renders 410 frames first (minutes under ASan), so slow.
if(GW_BUILD_SLOW_TESTS)
  gw_add_test(soak_test SOURCES soak/soak_test.cpp DEPS gw_host gw_can_drivers TIMEOUT 900 LABELS slow COST 60)
endif()
