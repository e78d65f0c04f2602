# The service channel (issue #4): ISO-TP (gw_protocol_isotp), the nanopb messages of
# service.proto (generated at build time into the build dir, never committed), their codec, the
# request handler and the bus endpoint (gw_protocol_service). Included from CMakeLists.txt.

# ISO-TP has no dependency on nanopb: always built.
gw_add_library(gw_protocol_isotp CORE SOURCES isotp.cpp PUBLIC_DEPS gw_core)
target_include_directories(gw_protocol_isotp PUBLIC ${PROJECT_SOURCE_DIR})
gw_add_test(protocol_isotp_test SOURCES isotp_test.cpp DEPS gw_protocol_isotp)

find_package(nanopb CONFIG QUIET)
set(GW_NANOPB_GENERATOR /usr/bin/nanopb_generator.py)
if(NOT TARGET nanopb::protobuf-nanopb-static OR NOT EXISTS ${GW_NANOPB_GENERATOR})
  message(STATUS "graspwatch: nanopb not found (Debian nanopb + libnanopb-dev): service channel codec not built")
  return()
endif()

set(GW_SERVICE_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${GW_SERVICE_GEN_DIR}/service.pb.c ${GW_SERVICE_GEN_DIR}/service.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GW_SERVICE_GEN_DIR}
  COMMAND /usr/bin/python3 ${GW_NANOPB_GENERATOR} -q -I ${CMAKE_CURRENT_SOURCE_DIR}
          -f ${CMAKE_CURRENT_SOURCE_DIR}/service.options -D ${GW_SERVICE_GEN_DIR} service.proto
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/service.proto ${CMAKE_CURRENT_SOURCE_DIR}/service.options
  COMMENT "nanopb: service.proto -> service.pb.{c,h}"
  VERBATIM)

# The generated C tables, compiled as nanopb emits them (generated code: no -Werror, and the
# header is a SYSTEM include so its declarations do not trip the C++ warning flags).
add_library(gw_protocol_service_pb STATIC ${GW_SERVICE_GEN_DIR}/service.pb.c)
target_include_directories(gw_protocol_service_pb SYSTEM PUBLIC ${GW_SERVICE_GEN_DIR})
target_link_libraries(gw_protocol_service_pb PUBLIC nanopb::protobuf-nanopb-static)

gw_add_library(gw_protocol_service CORE
               SOURCES service_codec.cpp service_handler.cpp service_endpoint.cpp
               PUBLIC_DEPS gw_protocol_isotp gw_app gw_core
               DEPS gw_protocol_service_pb)
target_include_directories(gw_protocol_service PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gw_protocol_service PUBLIC EIGEN_RUNTIME_NO_MALLOC)
gw_add_test(protocol_service_test
            SOURCES service_codec_test.cpp service_handler_test.cpp service_endpoint_test.cpp
            DEPS gw_protocol_service gw_protocol_service_pb)
