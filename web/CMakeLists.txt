# The report's three.js bundle: web/node_modules (npm ci from web/package-lock.json, run by
# scripts/setup.sh) bundled by esbuild (Debian package) into one classic script,
# <build>/share/motionvocab/three-player.js, which `motionvocab report` copies into each
# report. Without either, the report still renders and says the player is missing.
find_program(MV_ESBUILD esbuild)
set(three_dir ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three)
set(three_bundle ${CMAKE_BINARY_DIR}/share/motionvocab/three-player.js)
if(MV_ESBUILD AND EXISTS ${three_dir}/package.json)
  add_custom_command(OUTPUT ${three_bundle}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/motionvocab
    COMMAND ${MV_ESBUILD} ${CMAKE_CURRENT_SOURCE_DIR}/three_entry.js --bundle --format=iife --minify
            --log-level=warning --outfile=${three_bundle}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/three_entry.js ${three_dir}/package.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Bundling three.js for the report player")
  add_custom_target(mv_three_bundle ALL DEPENDS ${three_bundle})
  add_dependencies(motionvocab mv_three_bundle)
  set(MV_THREE_BUNDLE_BUILT ON PARENT_SCOPE)
else()
  message(STATUS "report player: no three.js bundle (needs esbuild and web/node_modules/three: run scripts/setup.sh)")
  set(MV_THREE_BUNDLE_BUILT OFF PARENT_SCOPE)
endif()
