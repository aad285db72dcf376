# `cmake --install build [--prefix DIR]`: the headers, the libraries, the command line,
# and a CMake package so that another project can `find_package(gammarl)` and link
#   gammarl::core     environments and their interface (Env, the registry, plug-ins): no LibTorch
#   gammarl::base     SAC, the trainer, sweeps and reports: no LibTorch (PPO is not in it)
#   gammarl::nn       all of that and PPO, whose half needs LibTorch
#   gammarl::gammarl  all
# (examples/cpp is such a project; docs/own-env.md). The libraries are static and position
# independent, so a plug-in (a shared library) can link gammarl::core too. Their own
# dependencies are Debian packages that the package config finds again.
include(CMakePackageConfigHelpers)

set_target_properties(gammarl_core PROPERTIES EXPORT_NAME core)
set_target_properties(gammarl_base PROPERTIES EXPORT_NAME base)
set_target_properties(gammarl_nn PROPERTIES EXPORT_NAME nn)
add_library(gammarl_all INTERFACE)
set_target_properties(gammarl_all PROPERTIES EXPORT_NAME gammarl)
target_link_libraries(gammarl_all INTERFACE gammarl_nn gammarl_core)

set(GAMMARL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gammarl)
install(TARGETS gammarl_core gammarl_base gammarl_nn gammarl_all EXPORT gammarlTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/gammarl/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gammarl
        FILES_MATCHING PATTERN "*.hpp")
# The command line: the launcher finds libgammarl_cli.so and libgammarl_cli_lite.so beside
# itself, and libgammarl_cli.so finds libgammarl_torch.so beside itself.
install(TARGETS gammarl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gammarl_cli gammarl_cli_lite gammarl_torch LIBRARY DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT gammarlTargets NAMESPACE gammarl:: DESTINATION ${GAMMARL_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gammarlConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/gammarlConfig.cmake
                              INSTALL_DESTINATION ${GAMMARL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/gammarlConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/gammarlConfig.cmake ${CMAKE_BINARY_DIR}/gammarlConfigVersion.cmake
        DESTINATION ${GAMMARL_CMAKE_DIR})
