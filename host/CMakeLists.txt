# gw_host: what a program wraps around the pipeline to run it, on the board or on a PC: the
# deployment loaded and the pipeline built on its one arena (pipeline_host), a recorded session
# replayed frame by frame (session_replay), the run loop's frame sources over a session or the
# simulator (frame_sources), simulated sessions written to disk (simulate_session), and
# `graspwatch run` wired (run_job: run_source, paced_bus, output_sink, sensor_recovery,
# run_summary), and every other command's job (replay_job with replay_csv, evaluate_job with
# evaluation_report, report_job, bench_job, demo_job, service_job with service_client,
# monitor_job, handsim_job, record_job, sensors_job, convert_job, calibrate_job with board_frame),
# and the drift check of `graspwatch run` (drift_check: the board measured on its own thread).
# It reads files, talks to the OS through drivers/ and allocates at start-up, so
# it is not core code; the graspwatch executable and the integration tests link it, nothing in
# src/ does.
gw_add_library(gw_host SOURCES pipeline_host.cpp sim_source.cpp simulate_session.cpp session_replay.cpp
               frame_sources.cpp paced_bus.cpp output_sink.cpp sensor_recovery.cpp run_source.cpp
               run_summary.cpp run_job.cpp monitor_job.cpp handsim_job.cpp replay_csv.cpp evaluation_report.cpp
               service_client.cpp output_file.cpp replay_job.cpp bench_job.cpp demo_job.cpp report_job.cpp evaluate_job.cpp
               service_job.cpp record_job.cpp sensors_job.cpp convert_job.cpp log_epoch.cpp calibrate_job.cpp
               board_frame.cpp drift_check.cpp
               INCLUDES ${PROJECT_SOURCE_DIR}
               PUBLIC_DEPS gw_app gw_runtime gw_sim gw_recording gw_config_yaml gw_protocol gw_openni2
                           gw_can_drivers
               DEPS gw_config_store gw_service gw_usb gw_sd_notify gw_steady_clock gw_apriltag gw_board_yaml)
# The share folder's path only where it is used (an absolute path in every file's flags would
# keep the compiler cache from sharing objects between clones).
set_property(SOURCE pipeline_host.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             GW_DEFAULT_SHARE_DIR="${PROJECT_SOURCE_DIR}/board")

# graspwatch service's client against the module's service channel, in process.
gw_add_test(service_client_test SOURCES service_client_test.cpp DEPS gw_host gw_service gw_config_store)
# The evaluation report's pooling (objects by name, rigid controls, event latency medians).
gw_add_test(evaluation_report_test SOURCES evaluation_report_test.cpp DEPS gw_host)
gw_add_test(output_file_test SOURCES output_file_test.cpp DEPS gw_host)
gw_add_test(log_epoch_test SOURCES log_epoch_test.cpp DEPS gw_host)
# calibrate's pure parts: the outlier rule, the pose average, the rig.yaml text edit, the atomic
# replace with its .bak.
gw_add_test(calibrate_job_test SOURCES calibrate_job_test.cpp DEPS gw_host)
# The drift check's own rules (settings, period, handoff, busy skip, Apply), no run.
gw_add_test(drift_check_unit_test SOURCES drift_check_test.cpp DEPS gw_host gw_board_yaml)
