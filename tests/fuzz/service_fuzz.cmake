# Fuzz targets of the service channel (issue #4): ISO-TP reassembly (always) and the nanopb
# request decoder + handler (when nanopb is installed, as protocol/service.cmake). Seeds:
# corpus/isotp (frame records, see isotp_fuzz.cpp) and corpus/service (encoded requests with a
# leading state byte).
gw_add_fuzz(isotp SOURCES isotp_fuzz.cpp DEPS gw_protocol_isotp
            CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/isotp)
find_package(nanopb CONFIG QUIET)
if(TARGET nanopb::protobuf-nanopb-static AND EXISTS /usr/bin/nanopb_generator.py)
  gw_add_fuzz(service SOURCES service_fuzz.cpp DEPS gw_protocol_service
              CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/service)
endif()
