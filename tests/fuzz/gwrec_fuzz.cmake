# The .gwrec verifier (drivers/recording/gwrec_session.h): any bytes open as a session or fail
# with a message; an opened session's every frame can be viewed and read.
gw_add_fuzz(gwrec SOURCES gwrec_fuzz.cpp DEPS gw_recording_gwrec
            CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/gwrec)
