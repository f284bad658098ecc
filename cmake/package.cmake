# The CMake package (issue 14, item 4): `cmake --install` puts the libraries, their public
# headers, the `mightysim` binary and lib/cmake/mightysim/ (config, version and exported targets,
# namespace mightysim::) under the prefix. docs/api.md says how to consume it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MIGHTYSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mightysim)

# Makes TARGET (mightysim_NAME, with its public headers in ./include) a library of the package:
# the include folder is the source folder in the build and the prefix's include/ once installed,
# the headers are installed, and the exported target is mightysim::NAME.
function(mightysim_package_library target)
  string(REGEX REPLACE "^mightysim_" "" name ${target})
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${include_dir}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
  set_property(GLOBAL APPEND PROPERTY MIGHTYSIM_PACKAGE_LIBRARIES ${target})
endfunction()

# After every library's add_library: the umbrella target mightysim::mightysim (all libraries),
# the targets, the export and the config files.
function(mightysim_install_package)
  get_property(libraries GLOBAL PROPERTY MIGHTYSIM_PACKAGE_LIBRARIES)
  add_library(mightysim_package INTERFACE)
  add_library(mightysim::mightysim ALIAS mightysim_package)
  target_link_libraries(mightysim_package INTERFACE ${libraries})
  set_target_properties(mightysim_package PROPERTIES EXPORT_NAME mightysim)

  install(TARGETS ${libraries} mightysim_package EXPORT mightysimTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  install(EXPORT mightysimTargets NAMESPACE mightysim:: DESTINATION ${MIGHTYSIM_CMAKE_DIR}
          COMPONENT development)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mightysimConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/package/mightysimConfig.cmake
                                INSTALL_DESTINATION ${MIGHTYSIM_CMAKE_DIR})
  # 0.x: a minor version may change the API, so only the same major.minor is compatible.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/mightysimConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/package/mightysimConfig.cmake
                ${PROJECT_BINARY_DIR}/package/mightysimConfigVersion.cmake
          DESTINATION ${MIGHTYSIM_CMAKE_DIR} COMPONENT development)
endfunction()
