# Aliases scan2bim::<module> for every library, and the installed package:
# headers, static libraries, the executable and scan2bimConfig.cmake, so that
# another project can find_package(scan2bim) (see samples/cpp_api/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SCAN2BIM_MODULES core formats sim stages eval registration pipeline batch)
set(SCAN2BIM_EXPORTED scan2bim)
foreach(m ${SCAN2BIM_MODULES})
  add_library(scan2bim::${m} ALIAS scan2bim_${m})
  set_target_properties(scan2bim_${m} PROPERTIES EXPORT_NAME ${m})
  list(APPEND SCAN2BIM_EXPORTED scan2bim_${m})
endforeach()
add_executable(scan2bim::scan2bim ALIAS scan2bim)
# formats/ falls back to this interface target when liblzf has no CMake config.
if(TARGET scan2bim_lzf)
  list(APPEND SCAN2BIM_EXPORTED scan2bim_lzf)
endif()

# Optional private dependencies the consumer's link needs as well.
get_target_property(_formats_links scan2bim_formats LINK_LIBRARIES)
get_target_property(_batch_links scan2bim_batch LINK_LIBRARIES)
set(SCAN2BIM_LZF_CONFIG OFF)
set(SCAN2BIM_WITH_FREENECT_LIB OFF)
set(SCAN2BIM_WITH_YAML OFF)
if("liblzf::liblzf" IN_LIST _formats_links)
  set(SCAN2BIM_LZF_CONFIG ON)
endif()
if("PkgConfig::FREENECT" IN_LIST _formats_links)
  set(SCAN2BIM_WITH_FREENECT_LIB ON)
endif()
if("yaml-cpp" IN_LIST _batch_links)
  set(SCAN2BIM_WITH_YAML ON)
endif()

set(SCAN2BIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/scan2bim)
install(TARGETS ${SCAN2BIM_EXPORTED} EXPORT scan2bimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/scan2bim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/scan2bim/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/scan2bim)
install(EXPORT scan2bimTargets NAMESPACE scan2bim:: DESTINATION ${SCAN2BIM_CMAKE_DIR})

configure_package_config_file(cmake/scan2bimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/scan2bimConfig.cmake INSTALL_DESTINATION ${SCAN2BIM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/scan2bimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/scan2bimConfig.cmake
  ${PROJECT_BINARY_DIR}/scan2bimConfigVersion.cmake DESTINATION ${SCAN2BIM_CMAKE_DIR})
