cmake_minimum_required(VERSION 3.10)
project(asv_headless)

set(ASV_HEADLESS_DEPS asv_common asv_estimation asv_evaluation asv_laser_assembler
  asv_map_anchoring asv_map_maintenance asv_msgs asv_simulation geometry_msgs nav_msgs rosbag roslib
  sensor_msgs tf2 tf2_msgs)
find_package(catkin REQUIRED COMPONENTS ${ASV_HEADLESS_DEPS})

catkin_package(CATKIN_DEPENDS ${ASV_HEADLESS_DEPS})

include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# The input read ahead and output.bag written on threads of their own (src/async_bag_io.cpp).
find_package(Threads REQUIRED)
add_executable(process_bag src/async_bag_io.cpp src/bag_inputs.cpp src/bag_processor.cpp
  src/bag_session.cpp src/process_bag.cpp)
target_link_libraries(process_bag ${catkin_LIBRARIES} Threads::Threads)
add_dependencies(process_bag ${catkin_EXPORTED_TARGETS})

# A simulated session's map scored against the scene truth (SA, DA, unknown, no-surface share).
add_library(${PROJECT_NAME}_truth_score src/map_truth_score.cpp)
target_link_libraries(${PROJECT_NAME}_truth_score ${catkin_LIBRARIES})
add_executable(score_map src/score_map.cpp)
target_link_libraries(score_map ${PROJECT_NAME}_truth_score ${catkin_LIBRARIES})
add_dependencies(score_map ${catkin_EXPORTED_TARGETS})

install(TARGETS process_bag score_map RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}_truth_score ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
catkin_install_python(PROGRAMS scripts/plot_map.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # End to end on a short simulated mission: every stage's accuracy, and byte-identical reruns.
  catkin_add_gtest(test_process_bag test/test_process_bag.cpp)
  target_link_libraries(test_process_bag ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_process_bag PRIVATE
    PROCESS_BAG_EXECUTABLE="$<TARGET_FILE:process_bag>"
    ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared")
  add_dependencies(test_process_bag process_bag)

  # process_bag's read-ahead and writer threads: order, bytes, errors, early stops.
  catkin_add_gtest(test_async_bag_io test/test_async_bag_io.cpp src/async_bag_io.cpp)
  target_include_directories(test_async_bag_io PRIVATE src)
  target_link_libraries(test_async_bag_io ${catkin_LIBRARIES} Threads::Threads
    ${GTEST_MAIN_LIBRARIES})

  # Issue 5: the paper's pole experiment on the simulated drift, estimators through process_bag.
  catkin_add_gtest(test_pole_experiment test/test_pole_experiment.cpp)
  target_link_libraries(test_pole_experiment ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_pole_experiment PRIVATE
    PROCESS_BAG_EXECUTABLE="$<TARGET_FILE:process_bag>")
  add_dependencies(test_pole_experiment process_bag)

  # Issue 6: the map built with registration against the one from the estimator's poses alone, on
  # a short simulated windy pass along the boathouse (truth: asv_simulation's ShoreScene).
  find_package(yaml-cpp REQUIRED)
  catkin_add_gtest(test_registration_consistency test/test_registration_consistency.cpp)
  target_include_directories(test_registration_consistency SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_registration_consistency ${catkin_LIBRARIES} ${YAML_CPP_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_registration_consistency PRIVATE
    PROCESS_BAG_EXECUTABLE="$<TARGET_FILE:process_bag>")
  add_dependencies(test_registration_consistency process_bag)

  # Every command-line tool of the stack answers --help (run through rosrun, after the build).
  catkin_add_gtest(test_cli_help test/test_cli_help.cpp)
  target_link_libraries(test_cli_help ${GTEST_MAIN_LIBRARIES})

  # The live graph on a replayed bag: boat.launch with simulated time, a 90 s simulated mission
  # played with rosbag play --clock at twice real time (pose error, sweeps, registrations, map saved and loaded).
  find_package(rostest REQUIRED)
  set(_replay_bag ${CMAKE_CURRENT_BINARY_DIR}/replay_windy_90s.bag)
  set(_windy ${CMAKE_CURRENT_SOURCE_DIR}/../asv_simulation/config/scenarios/windy_waves.yaml)
  add_custom_command(OUTPUT ${_replay_bag}
    COMMAND simulate_mission --scenario ${_windy} --output ${_replay_bag} --duration 90 --seed 2
    DEPENDS simulate_mission ${_windy}
    COMMENT "${PROJECT_NAME}: simulating the 90 s replay test bag")
  add_custom_target(${PROJECT_NAME}_replay_bag DEPENDS ${_replay_bag})
  add_executable(test_replay_mission EXCLUDE_FROM_ALL test/test_replay_mission.cpp)
  target_link_libraries(test_replay_mission ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(test_replay_mission ${PROJECT_NAME}_replay_bag ${catkin_EXPORTED_TARGETS})
  add_dependencies(tests test_replay_mission)
  add_rostest(test/replay_mission.test ARGS bag:=${_replay_bag} duration_s:=90
    DEPENDENCIES test_replay_mission)
  # ... and with the live map-fix loop closed (boat.launch map_feedback).
  add_rostest(test/replay_mission.test ARGS bag:=${_replay_bag} duration_s:=90 map_feedback:=true
    DEPENDENCIES test_replay_mission)
  # The replay runs at twice real time against the wall clock: alone, so that a parallel ctest
  # cannot starve it of CPU (its test name carries the bag path, hence the search).
  get_property(_tests DIRECTORY PROPERTY TESTS)
  foreach(_test ${_tests})
    if(_test MATCHES "rostest_replay_mission")
      set_tests_properties(${_test} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endforeach()

  # Issue 16's static accuracy (SA >= 99 %) on two 600 s sessions the demo does not use, simulated,
  # processed and scored against the scene truth by tools/run_seeds.py (make seeds runs 24).
  add_test(NAME seeds_static_accuracy
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh ${PYTHON_EXECUTABLE}
            ${CMAKE_CURRENT_SOURCE_DIR}/../tools/run_seeds.py ${CMAKE_CURRENT_BINARY_DIR}/seeds_test
            --runs windy_waves:7,calm_day:5 --jobs 1 --min-sa 99)

  # tools/process_bags.sh: a folder of bags in parallel (as one by one), a broken one named, and
  # a chain of sessions continuing one map. Run in the devel environment (rosrun).
  add_test(NAME process_bags
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh bash ${CMAKE_CURRENT_SOURCE_DIR}/test/test_process_bags.sh
            ${CMAKE_CURRENT_BINARY_DIR}/test_process_bags)

  # score_map's scorer on maps cast on the scene's surfaces with a known offset and known states.
  catkin_add_gtest(test_map_truth_score test/test_map_truth_score.cpp)
  target_include_directories(test_map_truth_score PRIVATE src)
  target_link_libraries(test_map_truth_score ${PROJECT_NAME}_truth_score ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
endif()
