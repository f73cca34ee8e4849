# `cmake --install`: the phasespace executable, the compare and golden libraries (with the
# layers they stand on: core, io, toml) and their headers, the docs, and a CMake package:
#   find_package(Phasespace)   (or find_package(phasespace))
# gives phasespace::compare, phasespace::golden, phasespace::phasespace (the executable),
# the header golden/gtest_matcher.h (MatchesGolden) and phasespace_add_golden_test(NAME MANIFEST).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(phasespace_installed_libraries phasespace_core phasespace_io phasespace_toml
    phasespace_compare phasespace_review_web phasespace_golden)
foreach(lib IN LISTS phasespace_installed_libraries)
  string(REPLACE "phasespace_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS phasespace EXPORT PhasespaceTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# serve and golden review run in phasespace-serve, which phasespace looks for beside itself and
# in ../libexec/phasespace (app/server_binary.h)
install(TARGETS phasespace-serve RUNTIME DESTINATION libexec/phasespace)
install(TARGETS ${phasespace_installed_libraries} EXPORT PhasespaceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(folder core io toml compare golden)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${folder}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/phasespace/${folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(phasespace_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Phasespace)
install(EXPORT PhasespaceTargets NAMESPACE phasespace:: DESTINATION ${phasespace_cmake_dir})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/PhasespaceConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/PhasespaceConfig.cmake
                              INSTALL_DESTINATION ${phasespace_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/PhasespaceConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
# find_package(phasespace) looks for phasespace-config.cmake: the same package
file(WRITE ${PROJECT_BINARY_DIR}/phasespace-config.cmake
     "include(\${CMAKE_CURRENT_LIST_DIR}/PhasespaceConfig.cmake)\n")
file(WRITE ${PROJECT_BINARY_DIR}/phasespace-config-version.cmake
     "include(\${CMAKE_CURRENT_LIST_DIR}/PhasespaceConfigVersion.cmake)\n")
install(FILES ${PROJECT_BINARY_DIR}/PhasespaceConfig.cmake
              ${PROJECT_BINARY_DIR}/PhasespaceConfigVersion.cmake
              ${PROJECT_BINARY_DIR}/phasespace-config.cmake
              ${PROJECT_BINARY_DIR}/phasespace-config-version.cmake
        DESTINATION ${phasespace_cmake_dir})
