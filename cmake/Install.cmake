# `make install` (cmake --install build --prefix P): the tool in P/bin, its image module
# in P/lib (where the tool looks, ../lib/ from the binary), the layer libraries and
# their headers, and a CMake package so that C++ users write
#   find_package(holistic REQUIRED)
#   target_link_libraries(app PRIVATE holistic::holistic)   # or holistic::scene, ...
# Headers go to P/include/holistic/<layer>/, included as "scene/io.h" as in this tree.
include(CMakePackageConfigHelpers)

set(holistic_layers geometry scene energy inference init learn eval render synth batch)
set(holistic_exported "")
foreach(layer ${holistic_layers})
  if(TARGET holistic_${layer})
    set_target_properties(holistic_${layer} PROPERTIES EXPORT_NAME ${layer})
    list(APPEND holistic_exported holistic_${layer})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/holistic/${layer}
            FILES_MATCHING PATTERN "*.h")
  endif()
endforeach()
# holistic::holistic: every layer.
add_library(holistic_all INTERFACE)
target_link_libraries(holistic_all INTERFACE ${holistic_exported})
set_target_properties(holistic_all PROPERTIES EXPORT_NAME holistic)
install(TARGETS ${holistic_exported} holistic_all EXPORT holisticTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/holistic)
if(TARGET holistic)
  install(TARGETS holistic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET holistic_images)
  # The tool looks for it at ../lib/ from its folder, whatever the libdir is called.
  install(TARGETS holistic_images LIBRARY DESTINATION lib)
endif()

set(holistic_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/holistic)
install(EXPORT holisticTargets NAMESPACE holistic:: DESTINATION ${holistic_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/holisticConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/holisticConfig.cmake INSTALL_DESTINATION ${holistic_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/holisticConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/holisticConfig.cmake ${PROJECT_BINARY_DIR}/holisticConfigVersion.cmake
        DESTINATION ${holistic_cmake_dir})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/holistic OPTIONAL)
