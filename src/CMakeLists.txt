# The pure core. Dependencies point one way: service -> app -> monitor, perception -> geometry,
# kinematics -> core. Nothing here links drivers/ or an OS library; only service/ links
# protocol/ (the wire contract below every layer but core/).
add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(kinematics)
add_subdirectory(perception)
add_subdirectory(monitor)
add_subdirectory(app)
add_subdirectory(service)
add_subdirectory(runtime)

