include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
get_property(_afm_modules GLOBAL PROPERTY AFM_MODULES)
install(TARGETS ${_afm_modules} afm_warnings EXPORT afmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(_t IN LISTS _afm_modules)
  string(REGEX REPLACE "^afm_" "" _m "${_t}")
  install(DIRECTORY lib/${_m}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(TARGETS afm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT afmTargets NAMESPACE afm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afm)
configure_package_config_file(cmake/afmConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/afmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/afmConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/afmConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/afmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afm)
