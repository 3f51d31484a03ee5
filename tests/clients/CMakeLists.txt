# Real clients of the exported files: the Khronos glTF validator (npm gltf-validator) and Blender (Debian
# blender). Both are installed by scripts/install-deps.sh; a missing one makes its test fail, never skip.
add_executable(export_fixtures export_fixtures.cc)
target_link_libraries(export_fixtures PRIVATE keysketch_test_support keysketch_io keysketch_solve)

set(KEYSKETCH_CLIENT_DIR ${CMAKE_CURRENT_BINARY_DIR}/exports)
add_test(NAME export_fixtures COMMAND export_fixtures ${KEYSKETCH_CLIENT_DIR}/library)
set_tests_properties(export_fixtures PROPERTIES FIXTURES_SETUP export_files)

# The command line end to end: reconstruct straight to each format, export a poses file, refuse bad input.
add_test(NAME export_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh $<TARGET_FILE:keysketch>
         $<TARGET_FILE:export_fixtures> ${CMAKE_SOURCE_DIR} ${KEYSKETCH_CLIENT_DIR}/cli)
set_tests_properties(export_cli PROPERTIES FIXTURES_SETUP export_files)

# npm ci into the build tree (node_modules never enters the source tree); --prefer-offline reuses npm's cache.
add_test(NAME gltf_validator_install
         COMMAND bash -c "cp '${CMAKE_CURRENT_SOURCE_DIR}/package.json' '${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json' . && npm ci --prefer-offline --no-audit --no-fund --loglevel=error"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(gltf_validator_install PROPERTIES FIXTURES_SETUP gltf_validator TIMEOUT 300)

add_test(NAME gltf_validator
         COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/validate.js ${KEYSKETCH_CLIENT_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(gltf_validator PROPERTIES FIXTURES_REQUIRED "export_files;gltf_validator"
                     ENVIRONMENT "NODE_PATH=${CMAKE_CURRENT_BINARY_DIR}/node_modules")

# One Blender launch imports every file of both manifests.
add_test(NAME blender_import
         COMMAND blender -b --factory-startup --python-exit-code 1 --python ${CMAKE_CURRENT_SOURCE_DIR}/check_blender.py --
                 ${KEYSKETCH_CLIENT_DIR}/library/manifest.json ${KEYSKETCH_CLIENT_DIR}/cli/manifest.json)
set_tests_properties(blender_import PROPERTIES FIXTURES_REQUIRED export_files TIMEOUT 900
                     FAIL_REGULAR_EXPRESSION "Traceback|Error:|FAILED")

# Retargeting onto characters Blender builds (docs/retargeting.md): written into the exports folder, so the
# validator checks them too; Blender then checks every keyframe against the poses file.
add_test(NAME retarget_characters
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/retarget_test.sh $<TARGET_FILE:keysketch> ${CMAKE_SOURCE_DIR}
                 ${KEYSKETCH_CLIENT_DIR}/retarget)
set_tests_properties(retarget_characters PROPERTIES FIXTURES_SETUP export_files TIMEOUT 300)
set(KEYSKETCH_RETARGETED ${KEYSKETCH_CLIENT_DIR}/retarget)
add_test(NAME blender_retarget
         COMMAND blender -b --factory-startup --python-exit-code 1 --python ${CMAKE_CURRENT_SOURCE_DIR}/check_retarget.py --
                 ${KEYSKETCH_RETARGETED}/poses.json ${CMAKE_SOURCE_DIR}/data/rig_maps
                 ${KEYSKETCH_RETARGETED}/rigs/mixamo.glb ${KEYSKETCH_RETARGETED}/mixamo.glb mixamo
                 ${KEYSKETCH_RETARGETED}/rigs/mixamo.glb ${KEYSKETCH_RETARGETED}/mixamo-text.gltf mixamo
                 ${KEYSKETCH_RETARGETED}/rigs/character-creator.glb ${KEYSKETCH_RETARGETED}/character-creator.glb character-creator
                 ${KEYSKETCH_RETARGETED}/rigs/unreal.glb ${KEYSKETCH_RETARGETED}/unreal.glb unreal
                 ${KEYSKETCH_RETARGETED}/rigs/unreal.glb ${KEYSKETCH_RETARGETED}/unreal-reconstructed.glb unreal
                 ${KEYSKETCH_RETARGETED}/rigs/rigify-metarig.glb ${KEYSKETCH_RETARGETED}/rigify-metarig.glb rigify-metarig
                 ${KEYSKETCH_RETARGETED}/rigs/anonymous.glb ${KEYSKETCH_RETARGETED}/anonymous.glb
                 ${KEYSKETCH_RETARGETED}/rigs/anonymous-truth.json)
set_tests_properties(blender_retarget PROPERTIES FIXTURES_REQUIRED export_files TIMEOUT 600
                     FAIL_REGULAR_EXPRESSION "Traceback|Error:|FAILED")
keysketch_label_tests(clients)
