# Fuzz targets of the TUM-folder decoders (drivers/recording/session_text.h, png_io.h), one per
# decoder, each with a seed corpus of valid files in corpus/<name>/.
set(GW_TUM_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
gw_add_fuzz(png SOURCES png_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/png)
gw_add_fuzz(tum_list SOURCES tum_list_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/tum_list)
gw_add_fuzz(camera_yaml SOURCES camera_yaml_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/camera_yaml)
gw_add_fuzz(rig_yaml SOURCES rig_yaml_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/rig_yaml)
gw_add_fuzz(joints_csv SOURCES joints_csv_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/joints_csv)
gw_add_fuzz(truth_csv SOURCES truth_csv_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/truth_csv)
gw_add_fuzz(candump SOURCES candump_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/candump)
gw_add_fuzz(session_yaml SOURCES session_yaml_fuzz.cpp DEPS gw_recording_tum CORPUS ${GW_TUM_CORPUS}/session_yaml)
