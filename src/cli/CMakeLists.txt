# The composition root: the graspwatch executable (exceptions allowed here: CLI11 uses them).
add_executable(graspwatch main.cpp pipeline_host.cpp sim_source.cpp config_command.cpp bench_command.cpp
               demo_command.cpp)
target_compile_options(graspwatch PRIVATE ${GW_WARNINGS})
target_compile_definitions(graspwatch PRIVATE GW_VERSION="${PROJECT_VERSION}"
                           GW_DEFAULT_SHARE_DIR="${PROJECT_SOURCE_DIR}/board")
target_link_libraries(graspwatch PRIVATE gw_app gw_config_yaml gw_sim gw_alloc_counter CLI11::CLI11)
