# `cmake --install BUILD [--prefix DIR]`: the programs in bin/, the DDS configuration where the
# installed programs look for it (share/pdsim/dds, found from the executable's place), the
# example scenarios and the docs. `cpack` (in BUILD) makes a Debian package of the same, its
# runtime dependencies taken from the programs' shared libraries (dpkg-shlibdeps).
include(GNUInstallDirs)

install(TARGETS pdsim pdsim-dem pdsim-dem-serve pdsim-adapter pdsim-coupled
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/deploy/dds/loopback.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pdsim/dds)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pdsim/scenarios)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pdsim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "pdsim maintainers <pdsim@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Co-simulation of particle dampers: a DEM particle solver coupled with structural models over DDS")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
