find_package(GTest REQUIRED)
include(GoogleTest)

function(sectornav_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main sectornav_warnings ${SECTORNAV_TEST_LIBS}
                        sectornav::scenario)
  target_compile_definitions(${name} PRIVATE SECTORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endfunction()

set(SECTORNAV_TEST_LIBS sectornav::core)
sectornav_test(test_loader test_loader.cpp)
sectornav_test(test_stats test_stats.cpp)
sectornav_test(test_simplify test_simplify.cpp)
sectornav_test(test_ray_text test_ray_text.cpp)
sectornav_test(test_map_clearance test_map_clearance.cpp)
sectornav_test(test_region_grid test_region_grid.cpp)

set(SECTORNAV_TEST_LIBS sectornav::sectors)
sectornav_test(test_features test_features.cpp)
sectornav_test(test_visibility test_visibility.cpp)
sectornav_test(test_sectors test_sectors.cpp)

# The command line: exit status and messages.
function(sectornav_cli_test name expect_code regex)
  string(REPLACE ";" "|" args "${ARGN}")  # kept as one argument; split again in the script
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECT=${expect_code} -DREGEX=${regex}
                   -DCMD=$<TARGET_FILE:sectornav> -DARGS=${args}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()
sectornav_cli_test(sectors_lab 0 "walls 30, corners 9"
  "sectors;scenarios/paper_lab.yaml;--geojson;${CMAKE_CURRENT_BINARY_DIR}/lab.geojson;--png;${CMAKE_CURRENT_BINARY_DIR}/lab.png")
sectornav_cli_test(bad_scenario 2 "bad_units.yaml:2:8: unknown unit 'furlong'"
  "sectors;tests/data/bad_units.yaml")
sectornav_cli_test(missing_file 2 "cannot open"
  "sectors;tests/data/does_not_exist.yaml")
sectornav_cli_test(bad_usage 2 "max-range" "sweep;scenarios/paper_lab.yaml")
sectornav_cli_test(range_below_min 2 "must exceed" "sectors;scenarios/paper_lab.yaml;--max-range;3")
# The sweep's table, row by row (a regression pin: the counts come from the
# exact overlay, whose sector counts test_sectors checks against brute force).
sectornav_cli_test(sweep 0 "150 +974 +12 +4 .*200 +1078 +13 +2 .*250 +1104 +14 +1 "
  "sweep;scenarios/sweep_room.yaml;--max-range;50,100,150,200,250;--csv;${CMAKE_CURRENT_BINARY_DIR}/sweep.csv;--png;${CMAKE_CURRENT_BINARY_DIR}/sweep.png")

# The GeoJSON written above parses and holds the documented feature kinds.
add_test(NAME cli.geojson_schema
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_geojson.py ${CMAKE_CURRENT_BINARY_DIR}/lab.geojson)
set_tests_properties(cli.geojson_schema PROPERTIES DEPENDS cli.sectors_lab)

# The simulated robot from the command line.
sectornav_cli_test(scan_lab 0 "480 readings"
  "scan;scenarios/paper_lab.yaml;--pose;225,25,30;--no-noise;--json;${CMAKE_CURRENT_BINARY_DIR}/scan.json")
add_test(NAME cli.scan_json_schema
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_scan_json.py
                 ${CMAKE_CURRENT_BINARY_DIR}/scan.json ${CMAKE_CURRENT_BINARY_DIR}/lab.geojson)
set_tests_properties(cli.scan_json_schema PROPERTIES DEPENDS "cli.scan_lab;cli.sectors_lab")
sectornav_cli_test(scan_pose_in_obstacle 2 "outside the free space"
  "scan;scenarios/paper_lab.yaml;--pose;60,70,0")
sectornav_cli_test(scan_pose_against_wall 2 "overlaps a wall"
  "scan;scenarios/paper_lab.yaml;--pose;3,100,0")
sectornav_cli_test(scan_bad_pose 2 "pose"
  "scan;scenarios/paper_lab.yaml;--pose;1,2")
sectornav_cli_test(drive_square 0 "ccw: odometry ends at .*cw: odometry ends at"
  "drive;scenarios/umbmark_hall.yaml;--square;3")
sectornav_cli_test(drive_square_too_big 2 "leaves free space"
  "drive;scenarios/paper_lab.yaml;--square;300")

# The simulator as an ARCOS robot, driven from the command line.
add_test(NAME cli.serve_arcos
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_serve_arcos.py $<TARGET_FILE:sectornav>
                 scenarios/paper_lab.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.serve_arcos PROPERTIES TIMEOUT 300)
sectornav_cli_test(arcos_bad_endpoint 2 "expected tcp:HOST:PORT or serial"
  "scan;scenarios/paper_lab.yaml;--backend;arcos;--connect;udp:somewhere")
sectornav_cli_test(serve_arcos_bad_jitter 2 "--jitter-ms must not exceed --latency-ms"
  "serve-arcos;scenarios/paper_lab.yaml;--latency-ms;50;--jitter-ms;80")
sectornav_cli_test(serve_arcos_bad_drop 2 "--drop.*not in range"
  "serve-arcos;scenarios/paper_lab.yaml;--drop;0.9")
sectornav_cli_test(sonar_bad_model 2 "bad_sonar_model.yaml:[0-9]+:[0-9]+: unknown sonar.model 'laser' \\(expected acoustic or ray\\)"
  "sectors;tests/data/bad_sonar_model.yaml")
sectornav_cli_test(arcos_needs_connect 2 "needs --connect"
  "scan;scenarios/paper_lab.yaml;--backend;arcos")
sectornav_cli_test(arcos_nobody_there 1 "cannot connect"
  "scan;scenarios/paper_lab.yaml;--backend;arcos;--connect;tcp:127.0.0.1:1")
sectornav_cli_test(serve_bad_tcp 2 "expected HOST:PORT"
  "serve-arcos;scenarios/paper_lab.yaml;--tcp;nowhere")

# One localization from the command line.
sectornav_cli_test(localize_lab 0 "precise"
  "localize;scenarios/paper_lab.yaml;--true;200,110,30;--believed;205,106,34;--sigma;6,6,5;--json;${CMAKE_CURRENT_BINARY_DIR}/localize.json")
add_test(NAME cli.localize_json
         COMMAND python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['kind']=='precise'; assert d['error']['position_m'] < 0.05; assert d['ellipse']['contains_truth']; assert len(d['matches'])>=2 and len(d['covariance'])==3; rl=d['region_list']; assert len(rl)==d['regions']; assert sorted(r['feature'] for r in rl if r['feature'] is not None)==sorted(m['feature'] for m in d['matches']); assert all(r['readings']>=3 and r['range']>0 for r in rl)"
                 ${CMAKE_CURRENT_BINARY_DIR}/localize.json)
set_tests_properties(cli.localize_json PROPERTIES DEPENDS cli.localize_lab)
sectornav_cli_test(localize_bad_sigma 2 "must be positive"
  "localize;scenarios/paper_lab.yaml;--true;200,110,30;--believed;205,106,34;--sigma;6,0,5")
# AMCL's likelihood-field model: one localization from the belief, precise here.
sectornav_cli_test(localize_mcl_field 0 "localize in paper-lab \\(mcl-field.*precise"
  "localize;scenarios/paper_lab.yaml;--true;200,110,30;--believed;205,106,34;--sigma;6,6,5;--method;mcl-field")
sectornav_cli_test(localize_unknown_method 2 "method"
  "localize;scenarios/paper_lab.yaml;--true;200,110,30;--believed;205,106,34;--sigma;6,6,5;--method;magic")

sectornav_cli_test(eval_localize 0 "sectors .*ekf .*mcl-field"
  "eval-localize;scenarios/paper_lab.yaml;--trials;5;--methods;sectors,ekf,mcl-field;--min-visibility;2;--csv;${CMAKE_CURRENT_BINARY_DIR}/eval.csv;--trials-csv;${CMAKE_CURRENT_BINARY_DIR}/eval_trials.csv")
add_test(NAME cli.eval_localize_trials_csv
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_eval_trials.py
                 ${CMAKE_CURRENT_BINARY_DIR}/eval_trials.csv ${CMAKE_CURRENT_BINARY_DIR}/eval.csv
                 5 2 0.0254)
set_tests_properties(cli.eval_localize_trials_csv PROPERTIES DEPENDS cli.eval_localize)
add_test(NAME cli.eval_localize_csv
         COMMAND python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); assert [x['method'] for x in r]==['sectors','ekf','mcl-field']; assert all(int(x['trials'])==5 and 0<=float(x['inside_rate'])<=1 for x in r)"
                 ${CMAKE_CURRENT_BINARY_DIR}/eval.csv)
set_tests_properties(cli.eval_localize_csv PROPERTIES DEPENDS cli.eval_localize)
sectornav_cli_test(eval_localize_expected_regions 0 "sectors .*ekf "
  "eval-localize;scenarios/paper_lab.yaml;--trials;5;--methods;sectors,ekf;--expected-regions")
sectornav_cli_test(eval_localize_no_unknown 2 "has no world.unknown_obstacles"
  "eval-localize;scenarios/sweep_room.yaml;--unknown-in-view")
sectornav_cli_test(eval_localize_bad_visibility 2 "exceeds the largest visibility number"
  "eval-localize;scenarios/paper_lab.yaml;--min-visibility;99")

# Formatting: every C++ file of the project is clang-format clean.
add_test(NAME format.clang_format
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)

# `--json -` writes nothing but the JSON to standard output.
add_test(NAME cli.json_stdout
         COMMAND sh -c "$<TARGET_FILE:sectornav> sectors scenarios/paper_lab.yaml --json - 2>/dev/null | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"sectors\"] == len(d[\"sector_list\"]) > 0'"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

set(SECTORNAV_TEST_LIBS sectornav::sim)
sectornav_test(test_sonar test_sonar.cpp)
sectornav_test(test_drive test_drive.cpp)
sectornav_test(test_world_contacts test_world_contacts.cpp)
set(SECTORNAV_TEST_LIBS sectornav::sim sectornav::sectors)
sectornav_test(test_sim_sectors test_sim_sectors.cpp)
set(SECTORNAV_TEST_LIBS sectornav::sim)
sectornav_test(test_sim_determinism test_sim_determinism.cpp)
sectornav_test(test_robot_conformance test_robot_conformance.cpp)
set(SECTORNAV_TEST_LIBS sectornav::arcos)
sectornav_test(test_arcos_codec test_arcos_codec.cpp)
set(SECTORNAV_TEST_LIBS sectornav::sim)
sectornav_test(test_arcos_link test_arcos_link.cpp)

# libFuzzer on the ARCOS packet reader: a short, fixed number of iterations.
add_test(NAME fuzz.arcos_reader
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBINARY=${CMAKE_CURRENT_BINARY_DIR}
                 -DFUZZ=arcos -DRUNS=200000 -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.cmake)
# And on the scenario loader, seeded with every scenario of the repository.
add_test(NAME fuzz.scenario_loader
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBINARY=${CMAKE_CURRENT_BINARY_DIR}
                 -DFUZZ=scenario -DRUNS=20000 -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.cmake)
set(SECTORNAV_TEST_LIBS sectornav::nav sectornav::sim)
sectornav_test(test_belief test_belief.cpp)
sectornav_test(test_scan_features test_scan_features.cpp)
sectornav_test(test_sector_localizer test_sector_localizer.cpp)
sectornav_test(test_expected_regions test_expected_regions.cpp)
sectornav_test(test_global_localizer test_global_localizer.cpp)
# The exploring drive as eval-localize makes it (tools/backends/global_trial).
target_link_libraries(test_global_localizer PRIVATE sectornav_tools_lib)
sectornav_cli_test(localize_global_lab 0 "localize --global in paper-lab .*within 3 in and 3 deg"
  "localize;scenarios/paper_lab.yaml;--global;--true;30,30,0")
sectornav_cli_test(localize_global_with_belief 2 "--global takes no --believed and no --sigma"
  "localize;scenarios/paper_lab.yaml;--global;--true;30,30,0;--sigma;1,1,1")
sectornav_cli_test(localize_needs_belief 2 "localize needs --believed X,Y,HEADING and --sigma"
  "localize;scenarios/paper_lab.yaml;--true;30,30,0")
sectornav_cli_test(run_start_unknown 0 "start unknown: global localization took [1-3] scan.*reached: goal reached"
  "run;scenarios/paper_lab.yaml;--start;unknown")
sectornav_cli_test(run_start_bad 2 "--start takes 'unknown'"
  "run;scenarios/paper_lab.yaml;--start;here")
sectornav_cli_test(batch_start_unknown 0 "paper-lab +sectors +2 +100.0%"
  "batch;scenarios/paper_lab.yaml;--seeds;2;--start;unknown;--out;${CMAKE_CURRENT_BINARY_DIR}/batch_start_unknown")
sectornav_cli_test(batch_start_bad 2 "--start takes 'unknown'"
  "batch;scenarios/paper_lab.yaml;--seeds;2;--start;here;--out;${CMAKE_CURRENT_BINARY_DIR}/never")
sectornav_cli_test(eval_localize_global 0 "global: no prior, up to 3 scans.*global-sectors"
  "eval-localize;scenarios/paper_lab.yaml;--global;--trials;10;--csv;${CMAKE_CURRENT_BINARY_DIR}/eval_global.csv")
# Both global methods on the same trials: the trials CSV adds up to the summary.
sectornav_cli_test(eval_localize_global_mcl 0 "global-sectors .*global-mcl-field"
  "eval-localize;scenarios/paper_lab.yaml;--global;--trials;5;--methods;global-sectors,global-mcl-field;--csv;${CMAKE_CURRENT_BINARY_DIR}/eval_global_mcl.csv;--trials-csv;${CMAKE_CURRENT_BINARY_DIR}/eval_global_mcl_trials.csv")
add_test(NAME cli.eval_localize_global_mcl_trials
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_eval_trials.py
                 ${CMAKE_CURRENT_BINARY_DIR}/eval_global_mcl_trials.csv
                 ${CMAKE_CURRENT_BINARY_DIR}/eval_global_mcl.csv 5 0 0.0254)
set_tests_properties(cli.eval_localize_global_mcl_trials PROPERTIES DEPENDS cli.eval_localize_global_mcl)
# Independent trials: trials 3 and 4 run alone are those of a run from 0,
# global (both methods) and tracking (all five): cli.NAME, cli.NAME_part and
# cli.NAME_same, the extra arguments given to both runs.
function(eval_independent_test name regex)
  set(full ${CMAKE_CURRENT_BINARY_DIR}/${name}.csv)
  set(part ${CMAKE_CURRENT_BINARY_DIR}/${name}_part.csv)
  set(run eval-localize scenarios/paper_lab.yaml ${ARGN} --independent-trials)
  sectornav_cli_test(${name} 0 "${regex}" ${run} --trials 5 --trials-csv ${full})
  sectornav_cli_test(${name}_part 0 "${regex}" ${run} --first-trial 3 --trials 2 --trials-csv ${part})
  add_test(NAME cli.${name}_same
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_independent_trials.py ${full} ${part} 3 2)
  set_tests_properties(cli.${name}_same PROPERTIES DEPENDS "cli.${name};cli.${name}_part")
endfunction()
eval_independent_test(eval_localize_independent_global "global-sectors .*global-mcl-field"
                      --global --methods global-sectors,global-mcl-field)
eval_independent_test(eval_localize_independent "sectors .*ekf")
sectornav_cli_test(eval_localize_first_trial_needs_independent 2 "--first-trial needs --independent-trials"
  "eval-localize;scenarios/paper_lab.yaml;--first-trial;3;--trials;2")
sectornav_cli_test(eval_localize_global_needs_flag 2 "a global method needs --global"
  "eval-localize;scenarios/paper_lab.yaml;--trials;2;--methods;global-mcl-field")
sectornav_cli_test(eval_localize_global_tracking_method 2 "--global takes the methods"
  "eval-localize;scenarios/paper_lab.yaml;--global;--trials;2;--methods;sectors")
sectornav_test(test_roadmap test_roadmap.cpp)
sectornav_test(test_obstacle_layer test_obstacle_layer.cpp)
sectornav_test(test_local_controller test_local_controller.cpp)
sectornav_test(test_subgoal test_subgoal.cpp)
sectornav_test(test_navigator test_navigator.cpp)
sectornav_test(test_scenarios test_scenarios.cpp)

# nav/ includes nothing of sim/, Box2D, the ARCOS backend or the scenario file
# (the link closure is checked when configuring); the layers below see no
# module above them and no scenario (docs/design.md).
add_test(NAME design.nav_does_not_use_sim
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/nav -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_sim.cmake)
add_test(NAME design.sectors_sees_only_core
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/sectors
                 "-DFORBID=sectornav/(robot|arcos|sim|nav)/|scenario/|box2d/"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_sim.cmake)
add_test(NAME design.core_sees_nothing_above
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/core
                 "-DFORBID=sectornav/(sectors|robot|arcos|sim|nav)/|scenario/|CGAL/|box2d/"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_sim.cmake)
add_test(NAME design.sim_sees_no_scenario
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/sim
                 "-DFORBID=sectornav/nav/|scenario/" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_sim.cmake)
add_test(NAME design.robot_interface_sees_no_backend
         COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/robot
                 "-DFORBID=sectornav/(arcos|sim|nav|sectors)/|scenario/"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_sim.cmake)

# The sector build's speed depends on tcmalloc (sectors/CMakeLists.txt):
# the programs must really load it.
if(SECTORNAV_TCMALLOC)
  add_test(NAME build.sectornav_uses_tcmalloc
           COMMAND ${CMAKE_COMMAND} -DFILE=$<TARGET_FILE:sectornav> -DLIB=libtcmalloc_minimal
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_linked.cmake)
endif()

# The navigator from the command line: a lab run reaches the goal and writes its record.
sectornav_cli_test(run_lab 0 "reached: goal reached"
  "run;scenarios/paper_lab.yaml;--json;${CMAKE_CURRENT_BINARY_DIR}/run_lab.json")
add_test(NAME cli.run_record
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_run_json.py ${CMAKE_CURRENT_BINARY_DIR}/run_lab.json)
set_tests_properties(cli.run_record PROPERTIES DEPENDS cli.run_lab)
sectornav_cli_test(run_blocked 1 "not reached: no path from"
  "run;tests/data/office_blocked.yaml")
# run --set: a scenario key from the command line (a replayed parameter-study run).
sectornav_cli_test(run_set 0 "reached: goal reached"
  "run;scenarios/paper_lab.yaml;--set;slip.slip_noise=0.01;--seed;2")
sectornav_cli_test(run_set_bad_value 2 "paper_lab.yaml: --set slip.friction=-3: slip.friction must be a friction coefficient"
  "run;scenarios/paper_lab.yaml;--set;slip.friction=-3")
sectornav_cli_test(run_set_no_value 2 "--set must be KEY=VALUE"
  "run;scenarios/paper_lab.yaml;--set;slip")
# run --png-at: one frame of the run at a chosen time, as the video shows it then.
sectornav_cli_test(run_png_at 0 "frame at t 60.0 s .*lab_t60.png"
  "run;scenarios/paper_lab.yaml;--png;${CMAKE_CURRENT_BINARY_DIR}/lab_t60.png;--png-at;60")
sectornav_cli_test(run_png_at_negative 2 "--png-at must be a robot time >= 0 s"
  "run;scenarios/paper_lab.yaml;--png;x.png;--png-at;-1")
sectornav_cli_test(run_png_at_needs_png 2 "--png-at needs --png FILE"
  "run;scenarios/paper_lab.yaml;--png-at;5")
sectornav_cli_test(run_bad_strategy 2 "--strategy must be"
  "run;scenarios/paper_lab.yaml;--strategy;teleport")
sectornav_cli_test(plan_lab 0 "path from .30.0, 30.0. to .220.0, 240.0.: [0-9]+ waypoints"
  "plan;scenarios/paper_lab.yaml;--png;${CMAKE_CURRENT_BINARY_DIR}/plan_lab.png")
sectornav_cli_test(plan_goal_near_wall 0 "ending 0.065 m from the goal, which lies nearer a wall than the robot fits"
  "plan;tests/data/near_wall_goal.yaml")
sectornav_cli_test(plan_bad_sampler 2 "bad_sampler.yaml:5:12: unknown planner.sampler 'grid'"
  "plan;tests/data/bad_sampler.yaml")

# Videos of runs (tools/, OpenCV).
set(SECTORNAV_TEST_LIBS sectornav_tools_lib)
sectornav_test(test_video test_video.cpp)
sectornav_test(test_pictures test_pictures.cpp)
sectornav_test(test_map_import test_map_import.cpp)
# Maps from the field through the command line: export, import, refusals.
sectornav_cli_test(export_map_lab 0 "export-map scenarios/paper_lab.yaml: 30 LINES \\(every wall\\), RobotHome, Goal, 1 Sim.BoxObstacle boxes"
  "export-map;scenarios/paper_lab.yaml;--out;${CMAKE_CURRENT_BINARY_DIR}/lab_export.map;--with-unknown")
sectornav_cli_test(import_map_lab 0 "boundary of 12 vertices, 4 obstacles .*walls 30, corners 9"
  "import-map;${CMAKE_CURRENT_BINARY_DIR}/lab_export.map;--units;inch;--close;0.25;--out;${CMAKE_CURRENT_BINARY_DIR}/lab_import.yaml")
set_tests_properties(cli.import_map_lab PROPERTIES DEPENDS cli.export_map_lab)
sectornav_cli_test(sectors_imported_lab 0 "walls 30, corners 9"
  "sectors;${CMAKE_CURRENT_BINARY_DIR}/lab_import.yaml")
set_tests_properties(cli.sectors_imported_lab PROPERTIES DEPENDS cli.import_map_lab)
# A start in free space but within the robot's reach of a wall: refused by
# the import, not by the first run.
sectornav_cli_test(import_map_start_footprint 2 "lab_export.map: the robot's footprint at the start \\(0.08, 1.52\\) m overlaps a wall or an obstacle"
  "import-map;${CMAKE_CURRENT_BINARY_DIR}/lab_export.map;--units;inch;--close;0.25;--start;3,60,0;--out;${CMAKE_CURRENT_BINARY_DIR}/never.yaml")
set_tests_properties(cli.import_map_start_footprint PROPERTIES DEPENDS cli.export_map_lab)
sectornav_cli_test(import_map_leaky 2 "leaky_room.map: the free space around the start \\(1.00, 1.00\\) m is not enclosed"
  "import-map;tests/data/leaky_room.map;--out;${CMAKE_CURRENT_BINARY_DIR}/never.yaml")
sectornav_cli_test(import_map_bad_line 2 "bad_line.map:5:13: expected a line x1 y1 x2 y2 in mm \\(a number\\), got '3x00'"
  "import-map;tests/data/bad_line.map;--out;${CMAKE_CURRENT_BINARY_DIR}/never.yaml")
sectornav_cli_test(import_map_neither 2 "not_a_map.yaml:1:1: neither a MobileRobots map"
  "import-map;tests/data/not_a_map.yaml;--out;${CMAKE_CURRENT_BINARY_DIR}/never.yaml")
sectornav_cli_test(import_map_missing 2 "does_not_exist.map: cannot open the map file"
  "import-map;tests/data/does_not_exist.map;--out;${CMAKE_CURRENT_BINARY_DIR}/never.yaml")
sectornav_cli_test(run_video 0 "video .*lab_run.mp4: [0-9]+ frames"
  "run;scenarios/paper_lab.yaml;--video;${CMAKE_CURRENT_BINARY_DIR}/lab_run.mp4;--size;640x360;--png;${CMAKE_CURRENT_BINARY_DIR}/lab_run.png")
sectornav_cli_test(run_bad_size 2 "--size must be WIDTHxHEIGHT"
  "run;scenarios/paper_lab.yaml;--video;x.mp4;--size;big")

# Bad input found before any work: each a clear message and status 2.
sectornav_cli_test(mistyped_subcommand 2 "unknown subcommand 'secotrs'; did you mean 'sectors'\\?"
  "secotrs;scenarios/paper_lab.yaml")
sectornav_cli_test(scenario_missing 2 "no/such.yaml: cannot open the scenario file: No such file or directory"
  "sectors;no/such.yaml")
sectornav_cli_test(scenario_is_directory 2 "scenarios: is a directory, not a scenario file"
  "sectors;scenarios")
sectornav_cli_test(scenario_infinite_range 2 "bad_inf_range.yaml:5:36: sonar.max_range must be a finite number, got '.inf'"
  "sectors;tests/data/bad_inf_range.yaml")
sectornav_cli_test(png_in_missing_folder 2 "cannot write 'nodir/x.png': the folder 'nodir' does not exist"
  "sectors;scenarios/paper_lab.yaml;--png;nodir/x.png")
sectornav_cli_test(json_in_missing_folder 2 "the folder 'nodir' does not exist"
  "run;scenarios/paper_lab.yaml;--json;nodir/r.json")
sectornav_cli_test(video_bad_extension 2 "cannot write 'x.svg': the extension must be .mp4"
  "run;scenarios/paper_lab.yaml;--video;x.svg")
sectornav_cli_test(png_bad_extension 2 "the extension must be .png"
  "plan;scenarios/paper_lab.yaml;--png;x.svg")
sectornav_cli_test(scan_pose_two_numbers 2 "--pose: At least 3 required but received 2"
  "scan;scenarios/paper_lab.yaml;--pose;1,2")
sectornav_cli_test(run_size_no_height 2 "--size must be WIDTHxHEIGHT in pixels \\(64 to 7680\\), got '10x'"
  "run;scenarios/paper_lab.yaml;--video;x.mp4;--size;10x")
sectornav_cli_test(batch_negative_seeds 2 "--seeds must be at least 1"
  "batch;scenarios/paper_lab.yaml;--seeds;-3;--out;${CMAKE_CURRENT_BINARY_DIR}/never")
sectornav_cli_test(batch_no_jobs 2 "--jobs must be at least 1"
  "batch;scenarios/paper_lab.yaml;--seeds;2;--jobs;0;--out;${CMAKE_CURRENT_BINARY_DIR}/never")
sectornav_cli_test(batch_shard_past_count 2 "--shard must be K/M with 1 <= K <= M, got '3/2'"
  "batch;scenarios/paper_lab.yaml;--seeds;2;--shard;3/2;--out;${CMAKE_CURRENT_BINARY_DIR}/never")
sectornav_cli_test(eval_zero_sigma 2 "--sigma: every standard deviation must be positive"
  "eval-localize;scenarios/paper_lab.yaml;--sigma;0,0,0;--trials;2")

# Batches: the same records with 1 or 2 workers and as shards, the CSV, the report.
add_test(NAME cli.batch_and_report
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_batch.py $<TARGET_FILE:sectornav>
                 scenarios/paper_lab.yaml ${CMAKE_CURRENT_BINARY_DIR}/batch_check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The report as a researcher reads it: failure videos, sections, embedded PNGs, replay commands.
add_test(NAME cli.batch_report_failures
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py $<TARGET_FILE:sectornav>
                 ${CMAKE_CURRENT_BINARY_DIR}/report_check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Job scripts (--slurm, --parallel): directives, shard arithmetic, run and merged = the study
# at once; submitted to Slurm where sbatch exists (skipped, saying so, otherwise).
add_test(NAME cli.batch_job_scripts
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_job_scripts.py
                 $<TARGET_FILE:sectornav> scenarios/paper_lab.yaml ${CMAKE_CURRENT_BINARY_DIR}/batch_jobs
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Shards merged: the study at once; missing, repeated, foreign and torn shards refused.
add_test(NAME cli.batch_merge
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_merge.py $<TARGET_FILE:sectornav>
                 scenarios/paper_lab.yaml ${CMAKE_CURRENT_BINARY_DIR}/batch_merge
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Parameter studies (--set): each group is the scenario edited by hand; CSVs,
# merge and report carry the values; bad keys and values refused before any run.
add_test(NAME cli.batch_set
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_batch_set.py $<TARGET_FILE:sectornav>
                 scenarios/paper_lab.yaml ${CMAKE_CURRENT_BINARY_DIR}/batch_set
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# An interrupted study: SIGINT to the main process stops the workers, no run
# cut short is recorded, exit 130; --resume runs the rest, identical to the
# study at once; a changed scenario is refused; a failed run gives exit 1.
add_test(NAME cli.batch_interrupt_resume
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_batch_interrupt.py
                 $<TARGET_FILE:sectornav> scenarios/paper_lab.yaml tests/data/office_blocked.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/batch_interrupt
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The navigator over ARCOS against the served simulator (real time, about 30 s).
add_test(NAME cli.run_over_arcos
         COMMAND /usr/bin/env python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_run_arcos.py $<TARGET_FILE:sectornav>
                 tests/data/arcos_trip.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The longest test (real time, about 100 s): started first so that it runs
# beside the others instead of after them.
set_tests_properties(cli.run_over_arcos PROPERTIES TIMEOUT 400 COST 10000)
