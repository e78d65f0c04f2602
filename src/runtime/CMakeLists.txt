# The board's runtime around the pipeline (pure, built with the core's flags and inside the
# purity check): the run loop and its seams (clock, frame source, service port), the joint
# track, the frame watchdog, the bus output encoder.
gw_add_module(runtime
  SOURCES bus_output.cpp frame_watchdog.cpp joint_track.cpp run_loop.cpp
  TESTS bus_output_test.cpp frame_watchdog_test.cpp
  DEPS gw_app gw_protocol gw_grasp gw_core)
