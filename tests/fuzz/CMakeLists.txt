# Fuzz targets, one per decoder (non-negotiable 3). See gw_add_fuzz in cmake/graspwatch.cmake.
gw_add_fuzz(urdf SOURCES urdf_fuzz.cpp DEPS gw_kinematics CORPUS ${PROJECT_SOURCE_DIR}/board/hands)
gw_add_fuzz(config SOURCES config_fuzz.cpp DEPS gw_config_yaml
            CORPUS ${PROJECT_SOURCE_DIR}/board/graspwatch.yaml)

# The TUM-folder decoders (drivers/recording/session_text.h, png_io.h), one per decoder, each
# with a seed corpus of valid files in corpus/<name>/.
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
gw_add_fuzz(png SOURCES png_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/png)
gw_add_fuzz(tum_list SOURCES tum_list_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/tum_list)
gw_add_fuzz(camera_yaml SOURCES camera_yaml_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/camera_yaml)
gw_add_fuzz(rig_yaml SOURCES rig_yaml_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/rig_yaml)
gw_add_fuzz(joints_csv SOURCES joints_csv_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/joints_csv)
gw_add_fuzz(truth_csv SOURCES truth_csv_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/truth_csv)
gw_add_fuzz(candump SOURCES candump_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/candump)
gw_add_fuzz(session_yaml SOURCES session_yaml_fuzz.cpp DEPS gw_recording_tum CORPUS ${corpus}/session_yaml)

# The .gwrec verifier (drivers/recording/gwrec_session.h): any bytes open as a session or fail
# with a message; an opened session's every frame can be viewed and read.
gw_add_fuzz(gwrec SOURCES gwrec_fuzz.cpp DEPS gw_recording_gwrec CORPUS ${corpus}/gwrec)

# The CAN frame decoders (protocol/frame_receiver.h): seeds are frame sequences the codecs
# encoded (see can_frames_fuzz.cpp for the record layout).
gw_add_fuzz(can_frames SOURCES can_frames_fuzz.cpp DEPS gw_protocol CORPUS ${corpus}/can_frames)
# The candump line codec (drivers/can/candump_line.h): one seed per frame kind (classic,
# extended, remote, FD, error, faults).
gw_add_fuzz(candump_line SOURCES candump_line_fuzz.cpp DEPS gw_candump_line CORPUS ${corpus}/candump_line)

# The service channel: ISO-TP reassembly (corpus/isotp: frame records, see isotp_fuzz.cpp) and
# the nanopb request decoder + handler (corpus/service: encoded requests with a leading state
# byte).
gw_add_fuzz(isotp SOURCES isotp_fuzz.cpp DEPS gw_protocol_isotp CORPUS ${corpus}/isotp)
gw_add_fuzz(service SOURCES service_fuzz.cpp DEPS gw_service CORPUS ${corpus}/service)

# The marker board description (drivers/markerboard/board_yaml.h): valid boards of both families
# and a few refused ones as seeds.
gw_add_fuzz(board_yaml SOURCES board_yaml_fuzz.cpp DEPS gw_board_yaml CORPUS ${corpus}/board_yaml)
