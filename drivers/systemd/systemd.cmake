# systemd service notification (sd_notify(3): READY / WATCHDOG / STATUS / STOPPING datagrams to
# $NOTIFY_SOCKET) without libsystemd: an OS edge for `graspwatch run` as a Type=notify service
# (board/systemd/graspwatch.service). Included from drivers/CMakeLists.txt.
add_library(gw_sd_notify STATIC systemd/sd_notify.cpp)
target_include_directories(gw_sd_notify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gw_sd_notify PRIVATE ${GW_WARNINGS})
target_link_libraries(gw_sd_notify PUBLIC gw_core)
gw_add_test(sd_notify_test SOURCES systemd/sd_notify_test.cpp DEPS gw_sd_notify)
