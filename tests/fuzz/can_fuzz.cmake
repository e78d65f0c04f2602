# Fuzz target of the CAN frame decoders (protocol/frame_receiver.h): seeds in corpus/can_frames/
# are frame sequences the codecs encoded (see can_frames_fuzz.cpp for the record layout).
gw_add_fuzz(can_frames SOURCES can_frames_fuzz.cpp DEPS gw_protocol
            CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/can_frames)
