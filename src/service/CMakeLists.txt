# The service channel: the nanopb messages of protocol/service.proto decoded into requests
# (service_codec), applied to the pipeline's configuration and the run settings
# (service_handler), answered over ISO-TP (service_endpoint), behind the run loop's ServicePort
# seam (service_channel). Pure: no I/O, no allocation.
gw_add_library(gw_service CORE
               SOURCES config_fields.cpp service_codec.cpp service_handler.cpp service_endpoint.cpp service_channel.cpp
               PUBLIC_DEPS gw_runtime gw_protocol_isotp gw_protocol gw_app gw_core
               DEPS gw_protocol_service_pb)
target_compile_definitions(gw_service PUBLIC EIGEN_RUNTIME_NO_MALLOC)
gw_add_test(service_test
            SOURCES service_codec_test.cpp service_handler_test.cpp service_endpoint_test.cpp
            DEPS gw_service gw_protocol_service_pb)
