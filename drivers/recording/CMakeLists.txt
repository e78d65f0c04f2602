# Recorded sessions (session.h): the TUM-style folder and the native .gwrec; gw_recording links
# both plus the OpenSession factory.

# The TUM-style session folder (tum_session.h): text decoders, PNG codec (libspng), reader/writer.
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET GLOBAL spng)
gw_add_library(gw_recording_tum SOURCES png_io.cpp session_text.cpp tum_session.cpp
               INCLUDES ${PROJECT_SOURCE_DIR}/drivers ${PROJECT_SOURCE_DIR}
               PUBLIC_DEPS gw_core DEPS yaml-cpp PkgConfig::SPNG gw_candump_line gw_bounded_file gw_file_messages)
gw_add_test(recording_tum_test SOURCES png_io_test.cpp session_text_test.cpp tum_session_test.cpp
            DEPS gw_recording_tum)

# The native recording `.gwrec` (gwrec_session.h): FlatBuffers, verified, memory-mapped. The
# test builds malformed buffers with the generated builder API directly.
# Every file carries a CRC-32 per 1 MiB section (gwrec_checksum.h, zlib's CRC-32).
find_package(ZLIB REQUIRED)
gw_add_library(gw_recording_gwrec SOURCES gwrec_session.cpp gwrec_checksum.cpp INCLUDES ${PROJECT_SOURCE_DIR}/drivers ${PROJECT_SOURCE_DIR}
               PUBLIC_DEPS gw_core DEPS gw_protocol_gwrec gw_bounded_file ZLIB::ZLIB)
gw_add_test(recording_gwrec_test SOURCES gwrec_session_test.cpp gwrec_checksum_test.cpp
            DEPS gw_recording_gwrec gw_protocol_gwrec)

gw_add_library(gw_recording SOURCES session.cpp INCLUDES ${PROJECT_SOURCE_DIR}/drivers
               PUBLIC_DEPS gw_recording_tum gw_recording_gwrec gw_core)
