# cmake --install BUILD --prefix P:
#   P/bin/eyecatch, with its data in P/share/eyecatch (plot scripts, golden/ for `regress`, scenes/),
#   found from the program's own path (tools/eyecatch/data_dir.h), so the prefix can move;
#   P/lib/libeyecatch_<module>.a and P/include/eyecatch/<module>/*.h (not internal/);
#   P/lib/cmake/eyecatch: eyecatchConfig.cmake, its version file and the targets eyecatch::<module>
#   and eyecatch::eyecatch (all of them).
include(CMakePackageConfigHelpers)

set(EYECATCH_MODULES core scenes render perception estimator motor sim)

# eyecatch::eyecatch: every module, for consumers that want the whole simulator.
add_library(eyecatch_all INTERFACE)
add_library(eyecatch::eyecatch ALIAS eyecatch_all)
set_target_properties(eyecatch_all PROPERTIES EXPORT_NAME eyecatch)
foreach(m ${EYECATCH_MODULES})
  target_link_libraries(eyecatch_all INTERFACE eyecatch::${m})
endforeach()

install(TARGETS eyecatch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(_eyecatch_libs eyecatch_flags eyecatch_all)
foreach(m ${EYECATCH_MODULES})
  list(APPEND _eyecatch_libs eyecatch_${m})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${m}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/eyecatch/${m}
          FILES_MATCHING PATTERN "*.h" PATTERN internal EXCLUDE)
endforeach()
install(TARGETS ${_eyecatch_libs} EXPORT eyecatchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# The program's data: the same layout as the build tree's share/eyecatch.
set(_eyecatch_data ${CMAKE_INSTALL_DATADIR}/eyecatch)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/plots/ DESTINATION ${_eyecatch_data} FILES_MATCHING PATTERN "plot_*.py")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tests/golden/ DESTINATION ${_eyecatch_data}/golden)
install(FILES ${PROJECT_SOURCE_DIR}/scenes/default.yaml DESTINATION ${_eyecatch_data}/scenes)

set(_eyecatch_cmake ${CMAKE_INSTALL_LIBDIR}/cmake/eyecatch)
install(EXPORT eyecatchTargets NAMESPACE eyecatch:: DESTINATION ${_eyecatch_cmake})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/eyecatchConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/eyecatchConfig.cmake INSTALL_DESTINATION ${_eyecatch_cmake})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/eyecatchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/eyecatchConfig.cmake ${CMAKE_BINARY_DIR}/cmake/eyecatchConfigVersion.cmake
        DESTINATION ${_eyecatch_cmake})
