# Extra CTest entries, included by tests/CMakeLists.txt: the `ikopt` program's contract and the
# install + link test. Each group is self-contained; append new groups at the end.

# ---- the ikopt program (tools/) -------------------------------------------------------------
# Each entry runs the built binary through tests/cli_test.cmake, which checks the exit code,
# stdout, that an error is exactly ONE line on stderr, and which files a run wrote (outputs are
# computed first and written atomically, so a failed run writes nothing).
# An argument under IKOPT_MODELS_DIR (the shared models, not in the repository) is a model the
# run needs: when it is absent the script prints "SKIPPED: models not found: <path> ..." and
# CTest reports the test as skipped.
if(TARGET ikopt_cli)
  set(_cli_check ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
  set(_cli_tmp ${CMAKE_CURRENT_BINARY_DIR}/cli_test_files)
  file(MAKE_DIRECTORY ${_cli_tmp})
  # ikopt_cli_test(<name> ARGS a|b|c [EXPECT_RC n] [STDOUT_REGEX re] [STDERR_ONE_LINE re]
  #                [INPUT_TEXT text] [WRITTEN f|g] [ABSENT f|g] [OUT_FILE f] [OUT_REGEX re]
  #                [TIMEOUT s])
  function(ikopt_cli_test name)
    cmake_parse_arguments(T ""
      "ARGS;EXPECT_RC;STDOUT_REGEX;STDERR_ONE_LINE;INPUT_TEXT;WRITTEN;ABSENT;OUT_FILE;OUT_REGEX;TIMEOUT"
      "" ${ARGN})
    set(defs -DIKOPT=$<TARGET_FILE:ikopt_cli> "-DARGS=${T_ARGS}")
    foreach(k EXPECT_RC STDOUT_REGEX STDERR_ONE_LINE WRITTEN ABSENT OUT_FILE OUT_REGEX)
      if(DEFINED T_${k})
        list(APPEND defs "-D${k}=${T_${k}}")
      endif()
    endforeach()
    if(DEFINED T_INPUT_TEXT)
      list(APPEND defs "-DINPUT_FILE=${_cli_tmp}/${name}.input" "-DINPUT_TEXT=${T_INPUT_TEXT}")
    endif()
    string(REPLACE "|" ";" _args "${T_ARGS}")
    set(_models "")
    foreach(a ${_args})
      string(FIND "${a}" "${IKOPT_MODELS_DIR}/" _at)
      if(_at EQUAL 0)
        list(APPEND _models "${a}")
      endif()
    endforeach()
    if(_models)
      string(REPLACE ";" "|" _models "${_models}")
      list(APPEND defs "-DMODELS=${_models}")
    endif()
    if(NOT DEFINED T_TIMEOUT)
      set(T_TIMEOUT 120)
    endif()
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${_cli_check}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT ${T_TIMEOUT}
      SKIP_REGULAR_EXPRESSION "SKIPPED: models not found")
  endfunction()

  # info on the embedded default: the tree, 8 DOF (7 arm + 1 finger; the second finger is a
  # mimic), the 7-DOF arm chain ending at panda_hand_tcp.
  ikopt_cli_test(cli.info_default ARGS info
    STDOUT_REGEX "total DOF: +8\n.*panda_joint1 +revolute +panda_link0 -> panda_link1 +0 +-2.8973 +2.8973 +rad.*panda_finger_joint2 +prismatic.*mimic.*panda_hand_tcp +\\(link\\) +7 DOF")
  ikopt_cli_test(cli.info_floating_base ARGS info|--model|${IKOPT_MODELS_DIR}/atlas/atlas_minimal_contact.urdf|--floating-base
    STDOUT_REGEX "total DOF: +36\n.*floating_base +floating +world -> pelvis +0 floating_base_x +-inf +inf +m")
  ikopt_cli_test(cli.info_missing_model ARGS info|--model|missing.urdf EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --model missing.urdf: cannot open file\n$")
  ikopt_cli_test(cli.info_not_a_urdf ARGS info|--model|@INPUT@ EXPECT_RC 1
    INPUT_TEXT "<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint></robot>"
    STDERR_ONE_LINE "^ikopt: --model .*info_not_a_urdf.input: .+\n$")
  ikopt_cli_test(cli.info_help ARGS info|--help STDOUT_REGEX "--model.*--floating-base")
  ikopt_cli_test(cli.unknown_option ARGS info|--frobnicate EXPECT_RC 2
    STDERR_ONE_LINE "^ikopt: .*--frobnicate.*\n$")
  ikopt_cli_test(cli.no_subcommand ARGS "" EXPECT_RC 2 STDERR_ONE_LINE "^ikopt: .*subcommand.*\n$")
  ikopt_cli_test(cli.unknown_command ARGS frob EXPECT_RC 2
    STDERR_ONE_LINE "^ikopt: unknown command 'frob' \\(commands: info, .*solve.*\n$")

  # solve: the shipped goal files converge on the embedded default and --out names every joint.
  ikopt_cli_test(cli.solve_panda_reach
    ARGS solve|--goals|data/goals/panda_reach.json|--out|${_cli_tmp}/panda_reach.out.json
    STDOUT_REGEX "priorities: +lexicographic.*status: +converged.*reach +pose +0 +1 .* yes\n.*rest +posture +1 +1 .* preference.*priority levels.*panda_joint1 +-?[0-9]"
    OUT_FILE ${_cli_tmp}/panda_reach.out.json
    OUT_REGEX "\"converged\": true.*\"joints\": {[^}]*\"panda_joint1\": -?[0-9][^}]*\"panda_joint7\": -?[0-9][^}]*\"panda_finger_joint1\"")
  ikopt_cli_test(cli.solve_panda_reach_hard ARGS solve|--goals|data/goals/panda_reach_hard.json
    STDOUT_REGEX "status: +converged.*reach +pose \\(hard\\) .* yes\n")
  # A pose file (or a bare {"dof": value} object) seeds a solve; other DOF keep the file's seed.
  ikopt_cli_test(cli.solve_seed ARGS solve|--goals|data/goals/panda_reach.json|--seed|@INPUT@
    INPUT_TEXT [=[{"joints": {"panda_joint4": -1.2, "panda_joint2": 0.3}}]=]
    STDOUT_REGEX "status: +converged")
  ikopt_cli_test(cli.solve_seed_unknown_joint ARGS solve|--goals|data/goals/panda_reach.json|--seed|@INPUT@
    INPUT_TEXT [=[{"joints": {"panda_joint9": 0.0}}]=] EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --seed .*solve_seed_unknown_joint.input.*panda_joint9.*\n$")
  # An unreachable target: the closest pose is still printed, the exit code says "not converged".
  ikopt_cli_test(cli.solve_unreachable ARGS solve|--goals|@INPUT@ EXPECT_RC 3
    INPUT_TEXT [=[{"goals": [{"type": "position", "frame": "panda_hand_tcp", "target": [2.5, 0, 0.3]}], "solver": {"max_restarts": 3}}]=]
    STDOUT_REGEX "status: +best-effort.*position#0 +position .* NO\n"
    STDERR_ONE_LINE "^ikopt: solve did not converge: best-effort: .*\n$")
  # Bad goal files and arguments fail cleanly: one line naming the option, the file and the field.
  ikopt_cli_test(cli.solve_bad_json ARGS solve|--goals|@INPUT@ EXPECT_RC 1
    INPUT_TEXT "{\"goals\": [ {\"type\": \"position\", \n"
    STDERR_ONE_LINE "^ikopt: --goals .*solve_bad_json.input.*\n$")
  ikopt_cli_test(cli.solve_unknown_frame ARGS solve|--goals|@INPUT@ EXPECT_RC 1
    INPUT_TEXT [=[{"goals": [{"type": "position", "frame": "panda_hnd", "target": [0.5, 0, 0.3]}]}]=]
    STDERR_ONE_LINE "^ikopt: --goals .*solve_unknown_frame.input:1: goals\\[0\\].frame: .*panda_hnd.*\n$")
  ikopt_cli_test(cli.solve_bad_target ARGS solve|--goals|@INPUT@ EXPECT_RC 1
    INPUT_TEXT "{\"goals\": [\n  {\"type\": \"position\", \"frame\": \"panda_hand\",\n   \"target\": [0.5, 0]}\n]}"
    STDERR_ONE_LINE "^ikopt: --goals .*solve_bad_target.input:3: goals\\[0\\].target: .*\n$")
  ikopt_cli_test(cli.solve_missing_goals_file ARGS solve|--goals|missing.json EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --goals missing.json: .*\n$")
  ikopt_cli_test(cli.solve_without_goals ARGS solve EXPECT_RC 2
    STDERR_ONE_LINE "^ikopt: --goals is required.*\n$")
  ikopt_cli_test(cli.solve_unknown_solver ARGS solve|--goals|data/goals/panda_reach.json|--solver|nope
    EXPECT_RC 1 STDERR_ONE_LINE "^ikopt: --solver nope: unknown solver \\(known: default, lm.*\\)\n$")
  ikopt_cli_test(cli.solve_out_unwritable
    ARGS solve|--goals|data/goals/panda_reach.json|--out|${_cli_tmp}/no/such/dir/out.json
    EXPECT_RC 1 STDERR_ONE_LINE "^ikopt: --out .*out.json.*\n$")
  ikopt_cli_test(cli.solve_help ARGS solve|--help STDOUT_REGEX "--goals FILE.*--seed FILE.*--solver NAME.*--out FILE")

  # ---- collision (ikopt check; solve with a collision goal) ---------------------------------
  set(_panda ${IKOPT_MODELS_DIR}/panda/panda.urdf)
  ikopt_cli_test(cli.check_panda ARGS check|--model|${_panda}
    STDOUT_REGEX "collision: +11 links with geometry, 39 pairs checked, 16 disabled\n.*panda_link0 +convex [0-9]+ vertices.*panda_leftfinger +box .*panda_link7 +panda_hand +rigid\n.*panda_link0 +panda_link1 +adjacent\n.*panda_link5 +panda_link7 +default\n")
  # The default-pose rule off: the three pairs in collision at the default pose are checked.
  ikopt_cli_test(cli.check_panda_keep_default ARGS check|--model|${_panda}|--keep-default-pairs
    STDOUT_REGEX "collision: +11 links with geometry, 42 pairs checked, 13 disabled\n")
  ikopt_cli_test(cli.check_panda_pose ARGS check|--model|${_panda}|--keep-default-pairs|--pose|@INPUT@
    INPUT_TEXT [=[{"panda_joint4": -0.1, "panda_joint2": 1.5}]=]
    STDOUT_REGEX "pose .*check_panda_pose.input: [1-9][0-9]* checked pairs closer than 0.05 m.*panda_link5 +panda_link7 +0\\.0[0-9]+\n")
  ikopt_cli_test(cli.check_panda_srdf ARGS check|--model|${_panda}|--srdf|@INPUT@
    INPUT_TEXT [=[<robot name="panda"><disable_collisions link1="panda_link1" link2="panda_link5" reason="Never"/></robot>]=]
    STDOUT_REGEX "38 pairs checked.*panda_link1 +panda_link5 +srdf\n")
  ikopt_cli_test(cli.check_panda_sampled ARGS check|--model|${_panda}|--pair-samples|300
    STDOUT_REGEX "panda_link0 +panda_link2 +never\n")
  ikopt_cli_test(cli.check_iiwa_primitives
    ARGS check|--model|${IKOPT_MODELS_DIR}/iiwa14/iiwa14_primitive_collision.urdf
    STDOUT_REGEX "iiwa_link_0 +cylinder r=0.139 length=0.17 +at \\(-0.015, 0, 0.07\\)")
  ikopt_cli_test(cli.check_missing_mesh ARGS check|--model|@INPUT@ EXPECT_RC 1
    INPUT_TEXT [=[<robot name="r"><link name="a"><collision><geometry><mesh filename="package://pkg/m/gone.stl"/></geometry></collision></link></robot>]=]
    STDERR_ONE_LINE "^ikopt: --model .*check_missing_mesh.input: link 'a': mesh 'package://pkg/m/gone.stl' not found \\(tried: .*gone.stl\\)\n$")
  ikopt_cli_test(cli.check_missing_mesh_ignored ARGS check|--model|@INPUT@|--ignore-missing-meshes
    INPUT_TEXT [=[<robot name="r"><link name="a"><collision><geometry><mesh filename="package://pkg/m/gone.stl"/></geometry></collision></link></robot>]=]
    STDOUT_REGEX "0 links with geometry")
  # package://NAME/REST through --package-path DIR (DIR/NAME/REST); without it, a one-line error.
  set(_pkg_urdf [=[<robot name="r"><link name="a"><collision><geometry><mesh filename="package://panda/meshes/collision/link0.stl"/></geometry></collision></link></robot>]=])
  ikopt_cli_test(cli.check_package_path
    ARGS check|--model|@INPUT@|--package-path|/nonexistent|--package-path|${IKOPT_MODELS_DIR}/panda/..
    INPUT_TEXT "${_pkg_urdf}" STDOUT_REGEX "a +convex [0-9]+ vertices.*link0.stl")
  ikopt_cli_test(cli.check_package_path_missing ARGS check|--model|@INPUT@ EXPECT_RC 1
    INPUT_TEXT "${_pkg_urdf}"
    STDERR_ONE_LINE "^ikopt: --model .*: link 'a': mesh 'package://panda/meshes/collision/link0.stl' not found.*\n$")
  ikopt_cli_test(cli.bench_collision_query ARGS bench|--collision-query|--model|${_panda}|--trials|50|--json|${_cli_tmp}/bench_collision.json
    STDOUT_REGEX "all pairs, narrow phase +39 +[0-9.]+ .*margin 0.01 m +39 +[0-9.]+"
    OUT_FILE ${_cli_tmp}/bench_collision.json
    OUT_REGEX "\"pairs\": 39.*\"per_pair_us\": [0-9.e+-]+")
  ikopt_cli_test(cli.bench_collision_query_default_model ARGS bench|--collision-query|--trials|5 EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --model panda .*: no self pair to check.*\n$")
  # The protocol on collision-free targets (bench/collision_protocol.h), judged by FCL: the table
  # and the JSON have both runs, the FCL counts and the time ratio. Not asserted: that no answer
  # collides (failed solves can still collide, docs/benchmarks.md), nor rates (wall-clock cap).
  set(_iiwa_prim ${IKOPT_MODELS_DIR}/iiwa14/iiwa14_primitive_collision.urdf)
  ikopt_cli_test(cli.bench_collision_protocol_iiwa
    ARGS bench|--collision|--model|${_iiwa_prim}|--base|iiwa_link_0|--tip|iiwa_link_7|--trials|50|--quiet|--json|${_cli_tmp}/bench_collision_protocol.json
    STDOUT_REGEX "collision protocol: .*N=50 collision-free targets.*judged by FCL.*default +collision goal +[0-9]+ +[0-9]+ +[0-9.]+ +[0-9]+ .*default +without .*mean time ratio"
    OUT_FILE ${_cli_tmp}/bench_collision_protocol.json
    OUT_REGEX "\"trials\": 50,.*\"target_draws\": [0-9]+,.*\"margin\": 0.0,.*\"level\": 1,.*\"with_goal\": .[^}]*\"solver\": \"default\",[^}]*\"solved\": [0-9]+,[^}]*\"in_collision\": [0-9]+,[^}]*\"mean_us\": [0-9.e+-]+,.*\"without_goal\": .[^}]*\"in_collision\": [0-9]+,.*\"mean_time_ratio\": [0-9.e+-]+")
  ikopt_cli_test(cli.bench_collision_protocol_hard
    ARGS bench|--collision|--model|${_iiwa_prim}|--base|iiwa_link_0|--tip|iiwa_link_7|--trials|5|--margin|0.01|--collision-hard|--quiet
    STDOUT_REGEX "goal margin 0.01 m, band 0.005 m, hard \\(d >= margin\\), 20 pairs.*default +collision goal +[0-9]+ +[0-9]+")
  ikopt_cli_test(cli.bench_collision_protocol_default_model ARGS bench|--collision|--trials|5 EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --collision: needs --model FILE with <collision> elements.*\n$")
  ikopt_cli_test(cli.bench_collision_protocol_bad_obstacle
    ARGS bench|--collision|--model|${_iiwa_prim}|--base|iiwa_link_0|--tip|iiwa_link_7|--trials|5|--obstacles|@INPUT@
    EXPECT_RC 1 INPUT_TEXT [=[{"obstacles": [{"shape": "sphere", "radius": -0.1}]}]=]
    STDERR_ONE_LINE "^ikopt: --obstacles .*bench_collision_protocol_bad_obstacle.input:1: obstacles\\[0\\].radius: .*\n$")
  ikopt_cli_test(cli.bench_collision_both ARGS bench|--collision|--collision-query|--trials|5 EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --collision: give --collision or --collision-query, not both\n$")
  ikopt_cli_test(cli.check_default_model ARGS check STDOUT_REGEX "has no <collision> elements")
  ikopt_cli_test(cli.check_help ARGS check|--help
    STDOUT_REGEX "--package-path DIR.*--srdf FILE.*--pose FILE")
  ikopt_cli_test(cli.solve_panda_table ARGS solve|--model|${_panda}|--goals|data/goals/panda_table.json
    STDOUT_REGEX "status: +converged.*clear +collision .* yes\n.*collision 'clear': closest pair [a-z_0-9]+ / [a-z_0-9]+ at 0\\.0[1-9]")
  # SolveResult::collision in the pose file: the closest pair, its distance and witnesses.
  ikopt_cli_test(cli.solve_panda_table_pose_file
    ARGS solve|--model|${_panda}|--goals|data/goals/panda_table.json|--out|${_cli_tmp}/panda_table_pose.json
    STDOUT_REGEX "closest pair [a-z_0-9]+ / [a-z_0-9]+ at 0\\.0[1-9][0-9]* m .*witnesses \\("
    OUT_FILE ${_cli_tmp}/panda_table_pose.json
    OUT_REGEX "\"collision\": {\n +\"term\": \"clear\",\n +\"a\": \"[a-z_0-9]+\",\n +\"b\": \"[a-z_0-9]+\",\n +\"distance\": 0\\.0[1-9][0-9]*,\n +\"margin\": 0\\.01,\n +\"p_WA\": .*\"p_WB\": .*\"pairs\": 60")
  ikopt_cli_test(cli.solve_collision_without_geometry ARGS solve|--goals|data/goals/panda_table.json
    EXPECT_RC 1 STDERR_ONE_LINE "^ikopt: --goals data/goals/panda_table.json.*goals\\[1\\].*no collision geometry.*\n$")
  # A mesh that resolves nowhere: reported when a collision goal needs it, not otherwise.
  ikopt_cli_test(cli.solve_collision_missing_mesh ARGS solve|--model|@INPUT@|--goals|tests/data/collision_self_only.json
    EXPECT_RC 1 INPUT_TEXT "${_pkg_urdf}"
    STDERR_ONE_LINE "^ikopt: --model .*: link 'a': mesh 'package://panda/meshes/collision/link0.stl' not found.*\n$")
  ikopt_cli_test(cli.solve_collision_bad_box ARGS solve|--model|${_panda}|--goals|@INPUT@ EXPECT_RC 1
    INPUT_TEXT [=[{"goals": [{"type": "collision", "obstacles": [{"shape": "box", "size": [0.2, -1, 0.2]}]}]}]=]
    STDERR_ONE_LINE "^ikopt: --goals .*solve_collision_bad_box.input:1: goals\\[0\\].obstacles\\[0\\].size\\[1\\]: .*\n$")
endif()

# ---- install + link test (examples/link_as_backend) -----------------------------------------
# Installs this build into a scratch prefix, builds the example against it with
# find_package(ikopt CONFIG REQUIRED) and runs it (exit 0 only if the solve converged), on the
# embedded default model and then on the shared UR5e URDF; without the UR5e file the script
# does everything else and then reports the test as skipped.
if(TARGET ikopt)
  set(_install_flags "")
  if(IKOPT_SANITIZE)
    set(_install_flags "-fsanitize=${IKOPT_SANITIZE}")
  endif()
  string(REPLACE ";" "|" _internal_headers "${IKOPT_INTERNAL_HEADERS}")
  add_test(NAME install.link_as_backend
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      "-DINTERNAL_HEADERS=${_internal_headers}"
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DCONFIG=$<CONFIG>
      -DCXX=${CMAKE_CXX_COMPILER} "-DCXX_FLAGS=${_install_flags}"
      -DUR5E_URDF=${IKOPT_MODELS_DIR}/ur5e/ur5e.urdf
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install.link_as_backend PROPERTIES LABELS install TIMEOUT 600
    SKIP_REGULAR_EXPRESSION "SKIPPED: models not found")
endif()

# ---- ikopt animate (character IK on BVH clips) ----------------------------------------------
# The same ikopt_cli_test (tests/cli_test.cmake) as above, with a longer timeout; the CMU clip
# is a shared model (skipped when absent).
if(TARGET ikopt_cli)
  set(_anim_tmp ${CMAKE_CURRENT_BINARY_DIR}/animate_test_files)
  file(MAKE_DIRECTORY ${_anim_tmp})
  set(_clip ${IKOPT_MODELS_DIR}/bvh_cmu/131_01.bvh)

  # Priorities: with the default lexicographic levels the posture preference never moves a
  # locked foot, whatever its weight (issue #14: slide < 0.1 mm at posture weights 1e-3 and 1;
  # the weighted sum slides 1.7-2 mm at 1e-3 and 30-40 mm at 1). The whole-figure example with
  # its posture weight replaced; every foot's largest output slide must print as 0.0xxx mm.
  file(READ ${PROJECT_SOURCE_DIR}/examples/character/131_01_whole_figure.json _whole)
  foreach(_w 1e-3 1)
    string(REPLACE "{\"type\": \"posture\", \"weight\": 1e-5}"
      "{\"type\": \"posture\", \"weight\": ${_w}}" _whole_w "${_whole}")
    if(_whole_w STREQUAL _whole)
      message(FATAL_ERROR "extra_tests.cmake: the posture goal of 131_01_whole_figure.json changed")
    endif()
    file(WRITE ${_anim_tmp}/whole_posture_${_w}.json "${_whole_w}")
    set(_slide " +[0-9]+ +[0-9]+ +[0-9.]+ +0\\.0[0-9]*\n")
    ikopt_cli_test(cli.animate_priorities_posture_${_w} TIMEOUT 300
      ARGS animate|--bvh|${_clip}|--goals|${_anim_tmp}/whole_posture_${_w}.json|--limits|data/limits/cmu_limits.json|--out|${_anim_tmp}/whole_posture_${_w}.bvh
      STDOUT_REGEX "lexicographic priorities.*status: +994 converged.*left_toe +LeftToe${_slide}  left_ankle +LeftAnkle${_slide}  right_toe +RightToe${_slide}  right_ankle +RightAnkle${_slide}")
  endforeach()

  # The whole clip (994 frames), foot locks, CMU limits: statistics, BVH and SVG written.
  # scripts/make-finger-rig (issue #17, big figures): the CMU clip with finger (and toe) chains
  # loads in animate with the expected channel count and a short foot-lock edit converges.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME animate.finger_rig
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/finger_rig_test.py
      ${PROJECT_SOURCE_DIR}/scripts/make-finger-rig $<TARGET_FILE:ikopt_cli> ${_clip}
      ${PROJECT_SOURCE_DIR}/data/limits/cmu_limits.json
      ${PROJECT_SOURCE_DIR}/examples/character/131_01_foot_lock.json ${_anim_tmp}/finger_rig)
  set_tests_properties(animate.finger_rig PROPERTIES LABELS cli TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "SKIPPED: models not found")
  ikopt_cli_test(cli.animate_foot_lock TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|examples/character/131_01_foot_lock.json|--limits|data/limits/cmu_limits.json|--out|${_anim_tmp}/lock.bvh|--stats|${_anim_tmp}/lock.csv|--svg|${_anim_tmp}/lock.svg|--frames|0,200,400
    STDOUT_REGEX "edited: +frames 0\\.\\.993 \\(994\\).*status: +994 converged.*left_toe +LeftToe +10 "
    WRITTEN "${_anim_tmp}/lock.bvh|${_anim_tmp}/lock.csv|${_anim_tmp}/lock.svg"
    OUT_FILE ${_anim_tmp}/lock.csv
    OUT_REGEX "^frame,solve_us,solve_cpu_us,iterations,status,solver_status,left_toe,left_ankle,right_toe,right_ankle,posture#4,smoothness#5,max_joint_velocity,max_velocity_joint,root_speed,reason\n0,")
  # Bad input: clear one-line errors, nothing written.
  ikopt_cli_test(cli.animate_unknown_joint TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|@INPUT@|--out|${_anim_tmp}/bad1.bvh|--stats|${_anim_tmp}/bad1.csv
    INPUT_TEXT "{\"bvh_scale\": \"cmu\",\n \"goals\": [\n  {\"type\": \"foot_lock\", \"frame\": \"LeftFoot\"}]}"
    EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --goals .*cli.animate_unknown_joint.input:3: goals\\[0\\]\\.frame: 'LeftFoot' is neither a joint nor an End Site of the BVH.*\n$"
    ABSENT "${_anim_tmp}/bad1.bvh|${_anim_tmp}/bad1.csv")
  ikopt_cli_test(cli.animate_zero_frames TIMEOUT 300
    ARGS animate|--bvh|@INPUT@|--goals|examples/character/131_01_foot_lock.json|--out|${_anim_tmp}/bad2.bvh
    INPUT_TEXT "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 0\nFrame Time: 0.01\n"
    EXPECT_RC 1 STDERR_ONE_LINE "^ikopt: --bvh .*: the clip has no frames \\(Frames: 0\\)\n$"
    ABSENT "${_anim_tmp}/bad2.bvh")
  ikopt_cli_test(cli.animate_limits_unknown_channel TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|examples/character/131_01_foot_lock.json|--limits|@INPUT@|--out|${_anim_tmp}/bad3.bvh|--svg|${_anim_tmp}/bad3.svg
    INPUT_TEXT "{\n  \"LeftKnee\": {\n    \"Xrot\": [-5, 150]\n  }\n}\n"
    EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --limits .*cli.animate_limits_unknown_channel.input:3: LeftKnee.Xrot: unknown channel 'Xrot'.*\n$"
    ABSENT "${_anim_tmp}/bad3.bvh|${_anim_tmp}/bad3.svg")
  ikopt_cli_test(cli.animate_masses_bad_fraction TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|examples/character/131_01_foot_lock.json|--masses|@INPUT@|--out|${_anim_tmp}/bad5.bvh|--stats|${_anim_tmp}/bad5.csv
    INPUT_TEXT "{\"segments\": [\n  {\"joint\": \"LeftHip\", \"mass_fraction\": 1.2, \"com_fraction\": 0.4}]}\n"
    EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --masses .*cli.animate_masses_bad_fraction.input:2: segments\\[0\\]\\.mass_fraction: must be in \\[0, 1\\]\n$"
    ABSENT "${_anim_tmp}/bad5.bvh|${_anim_tmp}/bad5.csv")
  # The collision goal over bone capsules (issue #12): the reach into the torso runs, and a bad
  # capsule radius in the limits file or an unknown bone is a one-line error.
  ikopt_cli_test(cli.animate_collision_reach TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|examples/character/131_01_reach_collision.json|--limits|data/limits/cmu_limits.json|--out|${_anim_tmp}/reach.bvh|--stats|${_anim_tmp}/reach.csv
    STDOUT_REGEX "edited: +frames 840\\.\\.993 \\(154\\)"
    WRITTEN "${_anim_tmp}/reach.bvh|${_anim_tmp}/reach.csv"
    OUT_FILE ${_anim_tmp}/reach.csv
    OUT_REGEX "^frame,solve_us,solve_cpu_us,iterations,status,solver_status,left_toe,left_ankle,right_toe,right_ankle,chest_stays,reach,posture#6,smoothness#7,bodies,")
  ikopt_cli_test(cli.animate_collision_bad_radius TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|examples/character/131_01_reach_collision.json|--limits|@INPUT@|--out|${_anim_tmp}/bad6.bvh
    INPUT_TEXT "{\n  \"Chest\": {\"Xrotation\": [-25, 40],\n    \"radius\": -0.1}\n}\n"
    EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --limits .*cli.animate_collision_bad_radius.input:3: Chest.radius: expected a number >= 0 \\(m\\)\n$"
    ABSENT "${_anim_tmp}/bad6.bvh")
  ikopt_cli_test(cli.animate_collision_unknown_bone TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|@INPUT@|--out|${_anim_tmp}/bad7.bvh
    INPUT_TEXT "{\"bvh_scale\": \"cmu\",\n \"goals\": [\n  {\"type\": \"collision\", \"ignore_pairs\": [[\"LeftHand\", \"LeftForeArm\"]]}]}"
    EXPECT_RC 1
    STDERR_ONE_LINE "^ikopt: --goals .*cli.animate_collision_unknown_bone.input:3: goals\\[0\\]\\.ignore_pairs\\[0\\]\\[0\\]: 'LeftHand' is not a joint of the BVH\n$"
    ABSENT "${_anim_tmp}/bad7.bvh")
  ikopt_cli_test(cli.animate_frames_out_of_range TIMEOUT 300
    ARGS animate|--bvh|${_clip}|--goals|examples/character/131_01_foot_lock.json|--out|${_anim_tmp}/bad4.bvh|--svg|${_anim_tmp}/bad4.svg|--frames|0,5000
    EXPECT_RC 1 STDERR_ONE_LINE "^ikopt: --frames: 5000 is outside the edited range \\[0, 993\\]\n$"
    ABSENT "${_anim_tmp}/bad4.bvh|${_anim_tmp}/bad4.svg")
  ikopt_cli_test(cli.animate_help TIMEOUT 300 ARGS animate|--help
    STDOUT_REGEX "--bvh FILE.*--goals FILE.*--out FILE.*--limits FILE.*--masses FILE.*--stats FILE.*--svg FILE.*--frames.*--solver NAME")
  # ikopt retarget (issue #15): 131_01 on the Unitree H1 with the project's map, every output
  # written; bad maps and clips: one line naming the file, line and field, nothing written.
  set(_h1 ${IKOPT_MODELS_DIR}/unitree_h1/h1.urdf)
  ikopt_cli_test(cli.retarget_h1 TIMEOUT 300
    ARGS retarget|--bvh|${_clip}|--model|${_h1}|--map|data/retarget/h1_cmu.json|--out|${_anim_tmp}/h1.csv|--stats|${_anim_tmp}/h1_stats.csv|--svg|${_anim_tmp}/h1.svg
    STDOUT_REGEX "frames: +0\\.\\.993 \\(994\\).*status: +994 converged, 0 best-effort.*left_ankle_link<-LeftAnkle +[1-9][0-9]* .*quality: +worst contact slide 0\\.0[0-9]* mm; worst floor penetration 0\\.[0-9]* mm; worst joint speed (100\\.00|[0-9]?[0-9]\\.[0-9][0-9]) % of its limit"
    WRITTEN "${_anim_tmp}/h1.csv|${_anim_tmp}/h1_stats.csv|${_anim_tmp}/h1.svg"
    OUT_FILE ${_anim_tmp}/h1.csv
    OUT_REGEX "^frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,left_hip_yaw_joint,.*right_elbow_joint\n0,0,")
  set(_map_head "{\"bvh_scale\": \"cmu\", \"robot_root\": \"pelvis\",\n")
  set(_map_links "\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Hips\"},\n {\"robot\": \"left_ankle_link\", \"bvh\": \"LeftAnkle\", \"contact\": true}]}")
  function(ikopt_retarget_bad_map name text message)
    ikopt_cli_test(cli.retarget_${name} TIMEOUT 300
      ARGS retarget|--bvh|${_clip}|--model|${_h1}|--map|@INPUT@|--out|${_anim_tmp}/bad_${name}.csv|--stats|${_anim_tmp}/bad_${name}_s.csv|--svg|${_anim_tmp}/bad_${name}.svg
      INPUT_TEXT "${text}"
      EXPECT_RC 1
      STDERR_ONE_LINE "^ikopt: --map .*cli\\.retarget_${name}\\.input${message}.*\n$"
      ABSENT "${_anim_tmp}/bad_${name}.csv|${_anim_tmp}/bad_${name}_s.csv|${_anim_tmp}/bad_${name}.svg")
  endfunction()
  ikopt_retarget_bad_map(unknown_link
    "${_map_head}\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Hips\"},\n {\"robot\": \"left_foot\", \"bvh\": \"LeftAnkle\", \"contact\": true}]}"
    ":3: links\\[1\\]\\.robot: 'left_foot' is not a link of .*h1\\.urdf")
  ikopt_retarget_bad_map(unknown_bone
    "${_map_head}\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Pelvis\"}]}"
    ":2: links\\[0\\]\\.bvh: 'Pelvis' is neither a joint nor an End Site of the BVH")
  ikopt_retarget_bad_map(giant_clip
    "{\"bvh_scale\": 2.06, \"robot_root\": \"pelvis\",\n${_map_links}"
    ": bvh_scale: at 2\\.06 m per BVH unit the clip's figure is [0-9.]+ m tall")
  ikopt_retarget_bad_map(rest_outside_limits
    "${_map_head}\"rest_pose\": {\"left_knee_joint\": 3},\n${_map_links}"
    ":2: rest_pose\\.left_knee_joint: 3 is outside the joint's limits \\[-0\\.26, 2\\.05\\]")
  ikopt_retarget_bad_map(no_such_root
    "{\"bvh_scale\": \"cmu\", \"robot_root\": \"base_link\",\n${_map_links}"
    ":1: robot_root: 'base_link' is not a link of .*h1\\.urdf")
  ikopt_cli_test(cli.retarget_help TIMEOUT 300 ARGS retarget|--help
    STDOUT_REGEX "--bvh FILE.*--model FILE.*--map FILE.*--out FILE.*--stats FILE.*--svg FILE.*--frames a:b.*--solver NAME")
  # ikopt solve --svg: the seed and the solved pose of the Panda with the goal's target.
  ikopt_cli_test(cli.solve_svg TIMEOUT 300
    ARGS solve|--goals|data/goals/panda_reach.json|--svg|${_anim_tmp}/solve.svg
    WRITTEN "${_anim_tmp}/solve.svg" OUT_FILE ${_anim_tmp}/solve.svg
    OUT_REGEX "class=\"bone before\".*class=\"bone after\".*class=\"marker\"")
endif()
