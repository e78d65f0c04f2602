# Installation and the Debian package (issue #5, "Deployment files"). `cpack` in a build tree
# (host, aarch64 or board preset) writes graspwatch_<version>_<debarch>.deb with:
#   /usr/bin/graspwatch
#   /etc/graspwatch/graspwatch.yaml        board/graspwatch.yaml, URDF path made absolute (conffile)
#   /usr/share/graspwatch/hands/           the hands' URDFs (+ README.md)
#   /usr/lib/systemd/system/graspwatch.service                 board/systemd/
#   /usr/lib/udev/rules.d/70-graspwatch-sensors.rules          board/udev/
#   /usr/lib/systemd/network/80-graspwatch-can.network         board/network/ (can0 1 Mbit/s)
#   /usr/share/doc/graspwatch/                                 README.md, copyright
# Depends: computed at package time from the binary's DT_NEEDED and the libraries' shlibs files
# (cmake/packaging_depends.cmake); the maintainer scripts are board/debian/. Checked by
# scripts/package.sh. Included from the top CMakeLists.txt.
include(GNUInstallDirs)

set(GW_PKG_SHARE ${CMAKE_INSTALL_DATADIR}/graspwatch)  # usr/share/graspwatch
set(GW_PKG_ETC /etc/graspwatch)

install(TARGETS graspwatch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT graspwatch)

# The board default configuration: its URDF path is relative to the file's folder, which is
# /etc/graspwatch once installed, so the installed copy names the URDF under /usr/share.
file(READ ${PROJECT_SOURCE_DIR}/board/graspwatch.yaml _gw_yaml)
string(REGEX REPLACE "(\n  urdf: )hands/" "\\1/usr/share/graspwatch/hands/" _gw_yaml_installed "${_gw_yaml}")
if(_gw_yaml_installed STREQUAL _gw_yaml)
  message(FATAL_ERROR "packaging: board/graspwatch.yaml has no `urdf: hands/...` line to relocate")
endif()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/packaging/graspwatch.yaml CONTENT "${_gw_yaml_installed}")
install(FILES ${CMAKE_BINARY_DIR}/packaging/graspwatch.yaml DESTINATION ${GW_PKG_ETC}
        COMPONENT graspwatch)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/board/hands/ DESTINATION ${GW_PKG_SHARE}/hands
        COMPONENT graspwatch FILES_MATCHING PATTERN "*.urdf" PATTERN "README.md")
# The marker boards (board.yaml, issue #19) for graspwatch calibrate --board.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/board/boards/ DESTINATION ${GW_PKG_SHARE}/boards
        COMPONENT graspwatch FILES_MATCHING PATTERN "*.yaml")
install(FILES ${PROJECT_SOURCE_DIR}/board/systemd/graspwatch.service
        DESTINATION lib/systemd/system COMPONENT graspwatch)
install(FILES ${PROJECT_SOURCE_DIR}/board/udev/70-graspwatch-sensors.rules
        DESTINATION lib/udev/rules.d COMPONENT graspwatch)
install(FILES ${PROJECT_SOURCE_DIR}/board/network/80-graspwatch-can.network
        DESTINATION lib/systemd/network COMPONENT graspwatch)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/board/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT graspwatch)

# ---- CPack: one .deb
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME graspwatch)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR graspwatch)
set(CPACK_PACKAGE_CONTACT "graspwatch maintainers <maintainers@users.noreply.graspwatch.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "visual grasp supervision for robot hands (CAN module)")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Visual grasp supervision for robot hands.\n graspwatch turns depth frames and the hand's joint angles into grasp events (contact,\n deformation) sent on the CAN bus, after Mateo, Gil and Torres (Sensors 2016). This package\n installs the board's service, its configuration, the hands' URDFs and udev/network setup.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_SET_DESTDIR OFF)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # graspwatch_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_STRIP_FILES ON)
execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _gw_debarch
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(GW_CROSS_DEBARCH)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${GW_CROSS_DEBARCH})
else()
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_gw_debarch})
endif()
# adduser for the postinst's system user; udev/systemd are the board's own (not Depends).
set(GW_PKG_BASE_DEPENDS "adduser")
# dpkg-shlibdeps needs the target libraries installed through dpkg, which a cross build's
# unpacked sysroot is not: packaging_depends.cmake reads DT_NEEDED and the shlibs files instead.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_BINARY_DIR}/packaging/cpack_project_config.cmake)
set(GW_PKG_SHLIBS_DIRS /var/lib/dpkg/info)
if(GW_CROSS_SYSROOT)
  get_filename_component(_gw_debs ${GW_CROSS_SYSROOT}/../debs ABSOLUTE)
  list(APPEND GW_PKG_SHLIBS_DIRS ${_gw_debs})
endif()
file(GENERATE OUTPUT ${CPACK_PROJECT_CONFIG_FILE} CONTENT
"set(GW_PKG_BINARY \"$<$<TARGET_EXISTS:graspwatch>:$<TARGET_FILE:graspwatch>>\")
set(GW_PKG_ARCH \"${CPACK_DEBIAN_PACKAGE_ARCHITECTURE}\")
set(GW_PKG_NATIVE_ARCH \"${_gw_debarch}\")
set(GW_PKG_SHLIBS_DIRS \"${GW_PKG_SHLIBS_DIRS}\")
set(GW_PKG_BASE_DEPENDS \"${GW_PKG_BASE_DEPENDS}\")
include(\"${PROJECT_SOURCE_DIR}/cmake/packaging_depends.cmake\")
")
# The service reads and atomically rewrites its configuration: a conffile the admin (and the
# service channel) may change; dpkg asks before replacing a changed one on upgrade.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/packaging/conffiles CONTENT "${GW_PKG_ETC}/graspwatch.yaml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/packaging/conffiles
    ${PROJECT_SOURCE_DIR}/board/debian/postinst
    ${PROJECT_SOURCE_DIR}/board/debian/prerm
    ${PROJECT_SOURCE_DIR}/board/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
