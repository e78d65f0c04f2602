# The paper's volumes O, H, I (Eq. 12-14): thin wrappers over geometry's Quickhull.
list(APPEND GW_MONITOR_SOURCES object_hull.cpp)
list(APPEND GW_MONITOR_TESTS object_hull_test.cpp)
list(APPEND GW_MONITOR_DEPS gw_hull gw_kinematics)
# Fingertip-to-O gaps: the contact test that gates deformation pulses.
list(APPEND GW_MONITOR_SOURCES fingertip_contact.cpp)
list(APPEND GW_MONITOR_TESTS fingertip_contact_test.cpp)
