# The board's runtime around the pipeline (pure, built with the core's flags and inside the
# purity check): the bus output encoder.
gw_add_module(runtime SOURCES bus_output.cpp TESTS bus_output_test.cpp DEPS gw_protocol gw_monitor gw_core)
