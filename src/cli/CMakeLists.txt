# The composition root: the graspwatch executable (exceptions allowed here: CLI11 uses them).
set(GW_CLI_SOURCES main.cpp pipeline_host.cpp sim_source.cpp config_command.cpp bench_command.cpp demo_command.cpp)
set(GW_CLI_LIBS gw_app gw_config_yaml gw_sim gw_alloc_counter CLI11::CLI11)
if(TARGET gw_recording)
  list(APPEND GW_CLI_SOURCES session_replay.cpp replay_csv.cpp evaluation_report.cpp sim_command.cpp
       replay_command.cpp evaluate_command.cpp report_command.cpp convert_command.cpp)
  list(APPEND GW_CLI_LIBS gw_recording)
  set(GW_HAVE_RECORDING 1)
else()
  set(GW_HAVE_RECORDING 0)
endif()
add_executable(graspwatch ${GW_CLI_SOURCES})
target_compile_options(graspwatch PRIVATE ${GW_WARNINGS})
target_compile_definitions(graspwatch PRIVATE GW_VERSION="${PROJECT_VERSION}"
                           GW_DEFAULT_SHARE_DIR="${PROJECT_SOURCE_DIR}/board" GW_HAVE_RECORDING=${GW_HAVE_RECORDING})
target_link_libraries(graspwatch PRIVATE ${GW_CLI_LIBS})
