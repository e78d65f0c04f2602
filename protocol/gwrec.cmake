# The native recording schema: gwrec.fbs -> gwrec_generated.h (FlatBuffers C++), generated at
# build time by the system flatc (Debian flatbuffers-compiler 2.0.8); nothing is downloaded.
# Consumers link gw_protocol_gwrec and `#include "gwrec_generated.h"`.
find_program(FLATC flatc REQUIRED)
find_package(FlatBuffers CONFIG REQUIRED)

set(GW_GWREC_FBS ${CMAKE_CURRENT_SOURCE_DIR}/gwrec.fbs)
set(GW_GWREC_HEADER ${CMAKE_CURRENT_BINARY_DIR}/gwrec_generated.h)
add_custom_command(
  OUTPUT ${GW_GWREC_HEADER}
  COMMAND ${FLATC} --cpp --scoped-enums -o ${CMAKE_CURRENT_BINARY_DIR} ${GW_GWREC_FBS}
  DEPENDS ${GW_GWREC_FBS}
  COMMENT "flatc: gwrec.fbs -> gwrec_generated.h"
  VERBATIM)
add_custom_target(gw_protocol_gwrec_header DEPENDS ${GW_GWREC_HEADER})

add_library(gw_protocol_gwrec INTERFACE)
target_include_directories(gw_protocol_gwrec INTERFACE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gw_protocol_gwrec INTERFACE flatbuffers::flatbuffers)
# Consumers (in other directories) are built only after the header exists.
add_dependencies(gw_protocol_gwrec gw_protocol_gwrec_header)
