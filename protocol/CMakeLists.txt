# The wire contract: schemas (FlatBuffers .fbs, later .proto/.dbc) and pure codecs.
include(${CMAKE_CURRENT_SOURCE_DIR}/gwrec.cmake OPTIONAL)
