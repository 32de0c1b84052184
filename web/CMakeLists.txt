# The replay viewer's JavaScript (issue 9, docs/viewer.md). Included from the marked block at the end of the top
# CMakeLists.txt. Nothing here is required: without Node or web/node_modules the library, the program and the C++
# tests build as before, `oms replay --html` says "viewer bundle not built: run scripts/install-web.sh", and the
# browser test is skipped.
#
# The bundle (three.js + web/src, minified by esbuild) goes to <build>/share/oms/viewer.js; the program looks for it
# at <dir of the program>/../share/oms/viewer.js (build/bin/oms, or an installed prefix/bin/oms), or at
# $OMS_VIEWER_BUNDLE, and inlines it into each report.
find_program(OMS_NODE_EXECUTABLE node)
set(OMS_VIEWER_BUNDLE ${PROJECT_BINARY_DIR}/share/oms/viewer.js)
set(OMS_WEB_DIR ${CMAKE_CURRENT_LIST_DIR})
if(OMS_NODE_EXECUTABLE AND EXISTS ${OMS_WEB_DIR}/node_modules/esbuild AND EXISTS ${OMS_WEB_DIR}/node_modules/three)
  file(GLOB OMS_VIEWER_SOURCES CONFIGURE_DEPENDS ${OMS_WEB_DIR}/src/*.js)
  add_custom_command(OUTPUT ${OMS_VIEWER_BUNDLE}
    COMMAND ${OMS_NODE_EXECUTABLE} ${OMS_WEB_DIR}/build.mjs ${OMS_VIEWER_BUNDLE}
    DEPENDS ${OMS_VIEWER_SOURCES} ${OMS_WEB_DIR}/build.mjs ${OMS_WEB_DIR}/package-lock.json
    COMMENT "Bundling the replay viewer (web/) into share/oms/viewer.js"
    VERBATIM)
  add_custom_target(oms_viewer_bundle ALL DEPENDS ${OMS_VIEWER_BUNDLE})
  add_dependencies(oms_cli oms_viewer_bundle)
  install(FILES ${OMS_VIEWER_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/oms)
  message(STATUS "oms: the replay viewer bundle is built into ${OMS_VIEWER_BUNDLE}")
else()
  message(STATUS "oms: no node or web/node_modules: the replay viewer bundle is not built (scripts/install-web.sh)")
endif()

if(OMS_BUILD_TESTS)
  # the browser check: headless Debian chromium through playwright-core; exit 77 (skipped) without them
  add_test(NAME viewer.browser
    COMMAND bash ${OMS_WEB_DIR}/test/run_browser_test.sh $<TARGET_FILE:oms_cli> ${PROJECT_BINARY_DIR})
  set_tests_properties(viewer.browser PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
