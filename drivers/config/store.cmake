# Atomic persistence of the configuration (the service channel's writes): an OS edge (POSIX
# open/fsync/rename), built like gw_config_yaml. Included from drivers/CMakeLists.txt.
add_library(gw_config_store STATIC config/config_store.cpp)
target_include_directories(gw_config_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gw_config_store PRIVATE ${GW_WARNINGS})
target_link_libraries(gw_config_store PUBLIC gw_config_yaml)
gw_add_test(config_store_test SOURCES config/config_store_test.cpp DEPS gw_config_store)
