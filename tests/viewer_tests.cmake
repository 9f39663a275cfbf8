# CTest entries of the 3D viewer (`ikopt view`, `ikopt serve`; docs/viewer.md), included by
# tests/CMakeLists.txt after extra_tests.cmake (whose ikopt_cli_test it uses).
#   cli.view_* / cli.serve_*   the commands' contract (one-line errors, nothing written)
#   browser.*                  pages opened in headless Chromium (tests/browser/*.mjs, node +
#                              playwright-core from viewer/node_modules); SKIPPED with the reason
#                              when node, Chromium, playwright-core or the viewer bundle is absent
#   serve.load                 bench/serve_load: 2000 requests over 8 connections, malformed
#                              ones interleaved (the 20 000-request run: scripts/bench-serve)
if(NOT TARGET ikopt_cli)
  return()
endif()

set(_view_tmp ${CMAKE_CURRENT_BINARY_DIR}/view_test_files)
file(MAKE_DIRECTORY ${_view_tmp})

if(IKOPT_VIEWER_BUNDLE_FOUND)
  ikopt_cli_test(cli.view_default_pose
    ARGS view|--goals|data/goals/panda_reach.json|--out|${_view_tmp}/default.html
    STDOUT_REGEX "wrote .*default.html \\([0-9]+ KiB, 1 figure\\(s\\), 1 marker\\(s\\)\\)"
    OUT_FILE ${_view_tmp}/default.html
    OUT_REGEX "^<!doctype html>.*<script id=\"ikopt-scene\" type=\"application/json\">{\"figures\":.*\"name\":\"panda_link8\".*\"format\":\"ikopt-scene\".*\"markers\":..\"draggable\":false,\"goal\":\"pose\",\"name\":\"reach\",.*\"type\":\"target\".*</script>\n<script>\n.*</html>\n$")
  # The shared Panda: its collision meshes embedded as triangles, the table goal's obstacles.
  ikopt_cli_test(cli.view_panda_table
    ARGS view|--model|${IKOPT_MODELS_DIR}/panda/panda.urdf|--package-path|${IKOPT_MODELS_DIR}/panda|--goals|data/goals/panda_table.json|--out|${_view_tmp}/panda_table.html
    STDOUT_REGEX "wrote .*panda_table.html \\([0-9]+ KiB, 1 figure\\(s\\), 3 marker\\(s\\)\\)"
    OUT_FILE ${_view_tmp}/panda_table.html
    OUT_REGEX "\"name\":\"panda_link0\",\"shapes\":..\"indices\":\"[A-Za-z0-9+/=]+\",\"pose\":[^t]+\"type\":\"mesh\".*\"type\":\"obstacle\"")
  ikopt_cli_test(cli.view_missing_pose
    ARGS view|--pose|missing.json|--out|${_view_tmp}/missing_pose.html EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --pose missing.json: cannot open file\n$"
    ABSENT ${_view_tmp}/missing_pose.html)
  ikopt_cli_test(cli.view_bad_motion ARGS view|--motion|@INPUT@|--out|${_view_tmp}/bad_motion.html
    EXPECT_RC 1
    INPUT_TEXT "frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,panda_joint1\n0,0,0,0,0,0,0,0,1,0.1\n1,0.03,0,0,0,0,0,0,1,abc\n"
    STDERR_ONE_LINE "^ikopt: --motion .*bad_motion.input:3: panda_joint1: not a finite number: 'abc'\n$"
    ABSENT ${_view_tmp}/bad_motion.html)
  ikopt_cli_test(cli.view_motion_unknown_joint ARGS view|--motion|@INPUT@|--out|${_view_tmp}/unknown_joint.html
    EXPECT_RC 1
    INPUT_TEXT "frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,elbow\n0,0,0,0,0,0,0,0,1,0.1\n"
    STDERR_ONE_LINE "^ikopt: --motion .*unknown_joint.input: column 'elbow' is not a DOF of model panda\n$"
    ABSENT ${_view_tmp}/unknown_joint.html)
  ikopt_cli_test(cli.view_pose_and_bvh
    ARGS view|--bvh|${IKOPT_MODELS_DIR}/bvh_cmu/131_01.bvh|--pose|x.json|--out|${_view_tmp}/both.html
    EXPECT_RC 1 STDERR_ONE_LINE "^ikopt: --pose: a robot input \\(use --model\\); a clip takes --edited\n$"
    ABSENT ${_view_tmp}/both.html)
  ikopt_cli_test(cli.view_edited_other_clip
    ARGS view|--bvh|${IKOPT_MODELS_DIR}/bvh_cmu/131_01.bvh|--edited|@INPUT@|--out|${_view_tmp}/other.html
    EXPECT_RC 1
    INPUT_TEXT "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.0333\n0 0 0\n"
    STDERR_ONE_LINE "^ikopt: --edited .*: its hierarchy differs from --bvh .*\n$"
    ABSENT ${_view_tmp}/other.html)
  ikopt_cli_test(cli.serve_bad_port ARGS serve|--port|70000 EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --port 70000: expected 0..65535 \\(0: any free port\\)\n$")
else()
  ikopt_cli_test(cli.view_without_bundle ARGS view|--out|${_view_tmp}/none.html EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: the 3D viewer is not built into this ikopt .*\n$"
    ABSENT ${_view_tmp}/none.html)
endif()

# ---- browser tests --------------------------------------------------------------------------
find_program(IKOPT_NODE node)
set(_browser_skip "")
if(NOT IKOPT_NODE)
  set(_browser_skip "node not found (scripts/setup-deps installs nodejs)")
elseif(NOT IKOPT_VIEWER_BUNDLE_FOUND)
  set(_browser_skip "the viewer bundle was not built (bash scripts/build-viewer, then cmake again)")
elseif(IKOPT_SANITIZE)
  # The pages test the JavaScript and the scene, which a sanitizer build does not change; the
  # server's C++ runs under the sanitizers in serve.load below.
  set(_browser_skip "browser tests run in the release suite only (IKOPT_SANITIZE=${IKOPT_SANITIZE})")
endif()
set(_shots ${CMAKE_CURRENT_BINARY_DIR}/view_test_files/shots)
file(MAKE_DIRECTORY ${_shots})
# ikopt_browser_test(<name> <script> args...)
function(ikopt_browser_test name script)
  if(_browser_skip)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${_browser_skip}")
    set_tests_properties(${name} PROPERTIES LABELS browser SKIP_REGULAR_EXPRESSION "SKIPPED:")
    return()
  endif()
  add_test(NAME ${name}
    COMMAND ${IKOPT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/${script}
      --ikopt $<TARGET_FILE:ikopt_cli> --models ${IKOPT_MODELS_DIR}
      --viewer ${PROJECT_SOURCE_DIR}/viewer --work ${_view_tmp}/${name} ${ARGN}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS browser TIMEOUT 120 SKIP_RETURN_CODE 77
    RESOURCE_LOCK chromium)
endfunction()
ikopt_browser_test(browser.view_panda_solve view_test.mjs --case panda
  --shot ${_shots}/view_panda_solve.png)
ikopt_browser_test(browser.view_131_01_whole_figure view_test.mjs --case clip
  --shot ${_shots}/view_131_01_whole_figure.png)
ikopt_browser_test(browser.view_h1_motion view_test.mjs --case motion
  --shot ${_shots}/view_h1_motion.png)
ikopt_browser_test(browser.view_h1_retarget view_test.mjs --case retarget
  --shot ${_shots}/view_h1_retarget_131_01.png)
if(IKOPT_HAVE_HTTPLIB)
  ikopt_browser_test(browser.serve_drag serve_test.mjs --shot ${_shots}/serve_panda_drag.png)
  # ---- load -------------------------------------------------------------------------------
  add_test(NAME serve.load
    COMMAND $<TARGET_FILE:serve_load> --ikopt $<TARGET_FILE:ikopt_cli>
      --goals data/goals/panda_reach.json --goal reach --requests 2000 --connections 8
      --bad-every 25 --max-seconds 100 --json ${_view_tmp}/serve_load.json
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(serve.load PROPERTIES LABELS serve TIMEOUT 120 RUN_SERIAL TRUE)
endif()
