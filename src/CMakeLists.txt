# The pure core. Dependencies point one way: service -> runtime -> app -> grasp, perception,
# tracking -> geometry, kinematics -> core (cmake/graspwatch.cmake's GW_LAYER_ lists). Nothing here links
# drivers/ or an OS library; runtime/ and service/ link protocol/ (the wire contract, which
# knows core/ only).
add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(kinematics)
add_subdirectory(calibration)
add_subdirectory(perception)
add_subdirectory(tracking)
add_subdirectory(grasp)
add_subdirectory(app)
add_subdirectory(runtime)
add_subdirectory(service)

