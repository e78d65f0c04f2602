# Golden CAN vectors shared by the C++ codecs and firmware_link/ (issue #4), and the Wireshark
# dissector's test. Included OPTIONALly from protocol/CMakeLists.txt.
#  - protocol_golden_vectors_test: protocol/golden/can_vectors.txt is exactly what the C++
#    codecs produce, and every vector re-encodes / decodes as the file says (the C side's twin
#    is firmware_link_golden, defined in firmware_link/CMakeLists.txt).
#  - protocol_golden_vectors_update (a build target, not a test): regenerates the file.
#  - protocol_dissector: tshark with protocol/graspwatch.lua decodes the file's frames to the
#    values the C++ codecs put in (skipped, exit 77, when tshark is not installed).
if(GW_BUILD_TESTS)
  gw_add_test(protocol_golden_vectors_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/golden_vectors_test.cpp
              DEPS gw_protocol TIMEOUT 60)
  add_custom_target(protocol_golden_vectors_update
                    COMMAND ${CMAKE_COMMAND} -E env GW_GOLDEN_REGENERATE=1
                            $<TARGET_FILE:protocol_golden_vectors_test> --test-case=*checked-in*
                    DEPENDS protocol_golden_vectors_test
                    COMMENT "Regenerating protocol/golden/can_vectors.txt from the C++ codecs"
                    VERBATIM)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dissector_test.sh)
    add_test(NAME protocol_dissector
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dissector_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/graspwatch.lua
                     ${CMAKE_CURRENT_SOURCE_DIR}/golden/can_vectors.txt)
    set_tests_properties(protocol_dissector PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  endif()
endif()
