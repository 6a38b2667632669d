# Packaging (issue 9). `cmake --install BUILD [--prefix PREFIX]` gives
#   bin/radar4d
#   lib/radar4d/libradar4d_networks.so     loaded at run time (infer/model/network_module.hpp)
#   share/radar4d/scenes/, share/radar4d/assets/{environments,people,primitives,props,models/default}
#                                          the scene library and what it and the binary need, in
#                                          the source tree's layout (app/data_paths.hpp,
#                                          sim/scene/scene_loader.hpp find them from bin/radar4d)
#   include/radar4d/{core,sim,infer,render}/**.hpp, lib/libradar4d_*.a
#   lib/cmake/radar4d/                     find_package(radar4d): radar4d::sim, radar4d::infer,
#                                          radar4d::render (radar4d::core, radar4d::infer_data)
# The infer-only build installs the binary and the module only. Tests, benchmarks and tools are
# not installed. The folders are fixed (no GNUInstallDirs): the run-time lookups assume them.
include(CMakePackageConfigHelpers)

set(RADAR4D_INSTALL_DATADIR share/radar4d)
set(RADAR4D_INSTALL_CMAKEDIR lib/cmake/radar4d)

# LibTorch outside the system's folders (e.g. -DCMAKE_PREFIX_PATH=/opt/libtorch) stays found
# after installation; system libraries add no RPATH.
set_target_properties(radar4d radar4d_networks PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS radar4d RUNTIME DESTINATION bin)
install(TARGETS radar4d_networks LIBRARY DESTINATION lib/radar4d)

if(RADAR4D_INFER_ONLY)
  return()
endif()

install(DIRECTORY ${RADAR4D_ROOT}/scenes/ DESTINATION ${RADAR4D_INSTALL_DATADIR}/scenes)
install(DIRECTORY ${RADAR4D_ROOT}/assets/environments ${RADAR4D_ROOT}/assets/people
                  ${RADAR4D_ROOT}/assets/primitives ${RADAR4D_ROOT}/assets/props
        DESTINATION ${RADAR4D_INSTALL_DATADIR}/assets)
install(DIRECTORY ${RADAR4D_ROOT}/assets/models/default DESTINATION ${RADAR4D_INSTALL_DATADIR}/assets/models)

# The libraries' headers, rooted as in the repository: #include "sim/simulator.hpp".
foreach(module core sim infer render)
  install(DIRECTORY ${RADAR4D_ROOT}/${module} DESTINATION include/radar4d
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

set_target_properties(radar4d_core PROPERTIES EXPORT_NAME core)
set_target_properties(radar4d_infer_data PROPERTIES EXPORT_NAME infer_data)
set_target_properties(radar4d_infer PROPERTIES EXPORT_NAME infer)
set_target_properties(radar4d_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(radar4d_render PROPERTIES EXPORT_NAME render)
install(TARGETS radar4d_core radar4d_infer_data radar4d_infer radar4d_sim radar4d_render
        EXPORT radar4dTargets
        ARCHIVE DESTINATION lib)
install(EXPORT radar4dTargets NAMESPACE radar4d:: DESTINATION ${RADAR4D_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/radar4dConfig.cmake.in
  ${CMAKE_BINARY_DIR}/package/radar4dConfig.cmake
  INSTALL_DESTINATION ${RADAR4D_INSTALL_CMAKEDIR}
  PATH_VARS RADAR4D_INSTALL_DATADIR)
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/package/radar4dConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/package/radar4dConfig.cmake ${CMAKE_BINARY_DIR}/package/radar4dConfigVersion.cmake
        DESTINATION ${RADAR4D_INSTALL_CMAKEDIR})
