# The pure core. Dependencies point one way: app -> monitor, perception -> geometry,
# kinematics -> core. Nothing here links drivers/, protocol/ or an OS library.
add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(kinematics)
add_subdirectory(perception)
add_subdirectory(monitor)
add_subdirectory(app)

