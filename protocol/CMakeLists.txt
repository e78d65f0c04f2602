# The wire contract: schemas (the recording's gwrec.fbs, the service channel's service.proto, the
# bus's graspwatch.dbc) and the pure codecs of the CAN frames.

# The native recording schema: gwrec.fbs -> gwrec_generated.h (FlatBuffers C++), generated at
# build time by the system flatc (Debian flatbuffers-compiler); nothing is downloaded.
# Consumers link gw_protocol_gwrec and `#include "gwrec_generated.h"`.
find_program(FLATC flatc REQUIRED)
find_package(FlatBuffers CONFIG REQUIRED)
set(GW_GWREC_HEADER ${CMAKE_CURRENT_BINARY_DIR}/gwrec_generated.h)
add_custom_command(
  OUTPUT ${GW_GWREC_HEADER}
  COMMAND ${FLATC} --cpp --scoped-enums -o ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/gwrec.fbs
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gwrec.fbs
  COMMENT "flatc: gwrec.fbs -> gwrec_generated.h"
  VERBATIM)
add_custom_target(gw_protocol_gwrec_header DEPENDS ${GW_GWREC_HEADER})
gw_add_library(gw_protocol_gwrec INTERFACE INCLUDES ${CMAKE_CURRENT_BINARY_DIR} PUBLIC_DEPS flatbuffers::flatbuffers)
# Consumers (in other directories) are built only after the header exists.
add_dependencies(gw_protocol_gwrec gw_protocol_gwrec_header)

# The CAN wire contract (issue #4): graspwatch.dbc and its pure, allocation-free codecs.
# The wire has its own vocabulary (WireEventKind, WireFsmState): no header of the pipeline.
set(GW_PROTOCOL_SOURCES can_id_plan.cpp crc8.cpp e2e.cpp allegro_frames.cpp joint_frames.cpp
    arm_pose_frames.cpp event_frame.cpp status_frame.cpp measurement_frame.cpp frame_receiver.cpp tx_queue.cpp)
set(GW_PROTOCOL_TESTS crc8_test.cpp e2e_test.cpp can_id_plan_test.cpp allegro_frames_test.cpp
    joint_frames_test.cpp arm_pose_frames_test.cpp event_frame_test.cpp status_frame_test.cpp
    measurement_frame_test.cpp frame_receiver_test.cpp tx_queue_test.cpp)
gw_add_module(protocol SOURCES ${GW_PROTOCOL_SOURCES} TESTS ${GW_PROTOCOL_TESTS} DEPS gw_core)
target_compile_definitions(gw_protocol PUBLIC EIGEN_RUNTIME_NO_MALLOC)

# Independent cross-check against the DBC: protocol_golden prints frames the codecs encoded (as
# candump lines) with the values given and decoded; canmatrix (Debian python3-canmatrix, run by
# the system /usr/bin/python3) decodes them with graspwatch.dbc and must agree.
if(GW_BUILD_TESTS)
  add_executable(protocol_golden protocol_golden_test.cpp)
  target_compile_options(protocol_golden PRIVATE ${GW_WARNINGS} -Wno-conversion)
  target_link_libraries(protocol_golden PRIVATE gw_protocol)
  add_test(NAME protocol_dbc_crosscheck
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_crosscheck_test.py
                   $<TARGET_FILE:protocol_golden> ${CMAKE_CURRENT_SOURCE_DIR}/graspwatch.dbc)
  gw_test_timeout(protocol_dbc_crosscheck 120)
  # protocol_dbc_roundtrip: graspwatch.dbc through canmatrix DBC -> ARXML -> DBC and
  # DBC -> KCD -> DBC loses nothing canmatrix can carry (the test's header lists what it cannot),
  # no signal name is used twice, every [min|max] is encodable.
  add_test(NAME protocol_dbc_roundtrip
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_roundtrip_test.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/graspwatch.dbc ${CMAKE_CURRENT_BINARY_DIR}/dbc_roundtrip)
  gw_test_timeout(protocol_dbc_roundtrip 120)
endif()

# The service channel's transport and messages: ISO-TP (no dependency on nanopb) and the nanopb
# tables of service.proto, generated at build time into the build folder (never committed). The
# codec, handler and endpoint that give them meaning are src/service/.
gw_add_library(gw_protocol_isotp CORE SOURCES isotp.cpp PUBLIC_DEPS gw_core)
gw_add_test(protocol_isotp_test SOURCES isotp_test.cpp DEPS gw_protocol_isotp)
find_package(nanopb CONFIG REQUIRED)
find_program(GW_NANOPB_GENERATOR nanopb_generator.py PATHS /usr/bin REQUIRED)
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
# The generated C tables, compiled as nanopb emits them (GENERATED: no -Werror; the header is a
# SYSTEM include so its declarations do not trip the C++ warning flags).
gw_add_library(gw_protocol_service_pb GENERATED SOURCES ${GW_SERVICE_GEN_DIR}/service.pb.c
               SYSTEM_INCLUDES ${GW_SERVICE_GEN_DIR} PUBLIC_DEPS nanopb::protobuf-nanopb-static)

# Golden CAN vectors shared by the C++ codecs and firmware_link/, and the Wireshark dissector:
#  - protocol_golden_vectors_test: protocol/golden/can_vectors.txt is exactly what the C++
#    codecs produce, and every vector re-encodes / decodes as the file says (the C side's twin
#    is firmware_link_golden, defined in firmware_link/CMakeLists.txt).
#  - protocol_golden_vectors_update (a build target, not a test): regenerates the file.
#  - protocol_dissector: tshark with protocol/graspwatch.lua decodes the file's frames to the
#    values the C++ codecs put in (skipped, exit 77, when tshark is not installed).
if(GW_BUILD_TESTS)
  gw_add_test(protocol_golden_vectors_test SOURCES golden_vectors_test.cpp DEPS gw_protocol TIMEOUT 60)
  add_custom_target(protocol_golden_vectors_update
                    COMMAND ${CMAKE_COMMAND} -E env GW_GOLDEN_REGENERATE=1
                            $<TARGET_FILE:protocol_golden_vectors_test> --test-case=*checked-in*
                    DEPENDS protocol_golden_vectors_test
                    COMMENT "Regenerating protocol/golden/can_vectors.txt from the C++ codecs"
                    VERBATIM)
  # protocol_e2e_p01_vectors: protocol/golden/e2e_p01_vectors.txt is what its generator
  # computes with crcmod (Debian python3-crcmod) and a bit-by-bit AUTOSAR CRC chain, and every
  # E2E frame of can_vectors.txt carries that Profile 1 CRC (protocol_test and
  # firmware_link_golden check the C++ and C code against the same file).
  add_test(NAME protocol_e2e_p01_vectors
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/e2e_p01_vectors.py check
                   ${CMAKE_CURRENT_SOURCE_DIR}/golden/e2e_p01_vectors.txt ${CMAKE_CURRENT_SOURCE_DIR}/golden/can_vectors.txt)
  gw_test_timeout(protocol_e2e_p01_vectors 60)
  add_test(NAME protocol_dissector
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dissector_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/graspwatch.lua
                   ${CMAKE_CURRENT_SOURCE_DIR}/golden/can_vectors.txt)
  gw_test_timeout(protocol_dissector 120)
  set_tests_properties(protocol_dissector PROPERTIES SKIP_RETURN_CODE 77)
endif()
