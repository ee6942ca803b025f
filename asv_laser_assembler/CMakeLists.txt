cmake_minimum_required(VERSION 3.10)
project(asv_laser_assembler)

find_package(catkin REQUIRED COMPONENTS
  asv_common asv_msgs diagnostic_msgs geometry_msgs nav_msgs nodelet pluginlib rosbag roscpp
  sensor_msgs tf2 tf2_msgs tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(benchmark REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS asv_common asv_msgs diagnostic_msgs geometry_msgs nav_msgs nodelet roscpp
    sensor_msgs tf2 tf2_msgs
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# ROS-free core: never includes a ROS header.
add_library(${PROJECT_NAME}_core
  src/assembler_config.cpp
  src/file_io.cpp
  src/geometry_fit.cpp
  src/laser_assembler.cpp
  src/pole_analysis.cpp
  src/time_buffers.cpp)
target_link_libraries(${PROJECT_NAME}_core ${asv_common_LIBRARIES})

# ROS glue shared by the nodelet, the node and the bag tools (messages <-> core types, bag input).
add_library(${PROJECT_NAME}_ros
  src/ros/assembler_pipeline.cpp
  src/ros/assembler_ros.cpp
  src/ros/bag_input.cpp
  src/ros/conversions.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelets src/ros/assembler_nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
# Installed here for the classic pluginlib; for the ament one the function below installs its
# rewritten copy afterwards, which replaces this one.
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
asv_register_nodelet_plugins(XML nodelet_plugins.xml)

add_executable(assembler_node src/ros/assembler_node.cpp)
target_link_libraries(assembler_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(assemble_bag src/ros/assemble_bag.cpp)
target_link_libraries(assemble_bag ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(pole_experiment src/ros/pole_experiment.cpp)
target_link_libraries(pole_experiment ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

# Timing lives here, not in tests (built by the normal build, not registered as a test).
add_executable(bench_${PROJECT_NAME} bench/bench_laser_assembler.cpp)
set_target_properties(bench_${PROJECT_NAME} PROPERTIES OUTPUT_NAME bench_laser_assembler)
target_include_directories(bench_${PROJECT_NAME} PRIVATE test)
target_link_libraries(bench_${PROJECT_NAME} ${PROJECT_NAME}_core benchmark::benchmark)

# The same scan through the nodelet's message pipeline (TF screening, tf2 sampling, trimming).
add_executable(bench_${PROJECT_NAME}_pipeline bench/bench_pipeline.cpp)
set_target_properties(bench_${PROJECT_NAME}_pipeline PROPERTIES
  OUTPUT_NAME bench_laser_assembler_pipeline)
target_include_directories(bench_${PROJECT_NAME}_pipeline PRIVATE test src/ros)
target_link_libraries(bench_${PROJECT_NAME}_pipeline ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
  benchmark::benchmark)

# The peer of the assembler benchmark: ROS's laser_geometry (LaserProjection with a tf2 buffer) on
# the same scans, for tools/bench_peers.py (make bench-peers). Built only where laser_geometry is
# installed: Debian's liblaser-geometry-dev ships catkin's CMake config of it under
# /usr/lib/<arch>/cmake/laser_geometry, Noetic's ros-noetic-laser-geometry under /opt/ros/noetic.
find_package(laser_geometry QUIET)
if(laser_geometry_FOUND)
  add_executable(bench_${PROJECT_NAME}_laser_geometry_peer bench/bench_laser_geometry_peer.cpp)
  set_target_properties(bench_${PROJECT_NAME}_laser_geometry_peer PROPERTIES
    OUTPUT_NAME bench_laser_geometry_peer)
  target_include_directories(bench_${PROJECT_NAME}_laser_geometry_peer PRIVATE test)
  target_include_directories(bench_${PROJECT_NAME}_laser_geometry_peer SYSTEM PRIVATE
    ${laser_geometry_INCLUDE_DIRS})
  target_link_libraries(bench_${PROJECT_NAME}_laser_geometry_peer ${PROJECT_NAME}_core
    ${laser_geometry_LIBRARIES} ${catkin_LIBRARIES} benchmark::benchmark)
  install(TARGETS bench_${PROJECT_NAME}_laser_geometry_peer
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(STATUS "${PROJECT_NAME}: laser_geometry not found: its peer benchmark "
    "(bench_laser_geometry_peer, make bench-peers) is not built")
endif()

catkin_install_python(PROGRAMS scripts/plot_pole_experiment.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS assemble_bag assembler_node bench_${PROJECT_NAME} bench_${PROJECT_NAME}_pipeline
  pole_experiment
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Real recordings live outside the package; ASV_SHARED_DIR overrides this at run time.
  set(ASV_DEFAULT_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared)
  set(ASV_LASER_TEST_DEFS
    ASV_DEFAULT_SHARED_DIR="${ASV_DEFAULT_SHARED_DIR}"
    ASV_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

  catkin_add_gtest(test_${PROJECT_NAME}_core
    test/test_time_buffers.cpp
    test/test_assembler_geometry.cpp
    test/test_assembler_bad_input.cpp
    test/test_sweep_segmentation.cpp
    test/test_lazy_no_return_rays.cpp
    test/test_config_and_files.cpp
    test/test_pole_analysis.cpp)
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_${PROJECT_NAME}_core)
  target_compile_definitions(test_${PROJECT_NAME}_core PRIVATE ${ASV_LASER_TEST_DEFS})

  # Bad-input matrix, encoder stall and bounded memory through the nodelet's message pipeline
  # (in process, no master).
  catkin_add_gtest(test_${PROJECT_NAME}_pipeline test/test_assembler_pipeline.cpp)
  target_include_directories(test_${PROJECT_NAME}_pipeline PRIVATE src/ros)
  target_link_libraries(test_${PROJECT_NAME}_pipeline ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})

  catkin_add_gtest(test_${PROJECT_NAME}_real_room test/test_real_tilting_room.cpp)
  target_link_libraries(test_${PROJECT_NAME}_real_room ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_${PROJECT_NAME}_real_room PRIVATE ${ASV_LASER_TEST_DEFS})

  catkin_add_gtest(test_${PROJECT_NAME}_bag_tools test/test_bag_tools.cpp)
  target_link_libraries(test_${PROJECT_NAME}_bag_tools ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_${PROJECT_NAME}_bag_tools PRIVATE ${ASV_LASER_TEST_DEFS}
    ASSEMBLE_BAG_EXE="$<TARGET_FILE:assemble_bag>" POLE_EXPERIMENT_EXE="$<TARGET_FILE:pole_experiment>")
  add_dependencies(test_${PROJECT_NAME}_bag_tools assemble_bag pole_experiment)

  # System checks against the simulator's nodding laser: bags are simulated at test time by
  # asv_simulation's simulate_mission (a test dependency) and compared with its scene definition.
  # A workspace without asv_simulation (whitelist) builds everything else and says so.
  find_package(asv_simulation QUIET)
  if(NOT asv_simulation_FOUND)
    message(WARNING "${PROJECT_NAME}: asv_simulation not found: the system checks against the "
      "simulator (test_${PROJECT_NAME}_simulated) are not built")
  else()
    asv_workspace_program(ASV_SIMULATE_MISSION_EXE simulate_mission asv_simulation)
    if(asv_simulation_SOURCE_PREFIX)
      set(ASV_SIM_SCENARIO_DIR ${asv_simulation_SOURCE_PREFIX}/config/scenarios)
    else()
      set(ASV_SIM_SCENARIO_DIR ${asv_simulation_PREFIX}/share/asv_simulation/config/scenarios)
    endif()
    catkin_add_gtest(test_${PROJECT_NAME}_simulated test/test_simulated_nodding_laser.cpp)
    target_include_directories(test_${PROJECT_NAME}_simulated SYSTEM PRIVATE
      ${asv_simulation_INCLUDE_DIRS})
    target_link_libraries(test_${PROJECT_NAME}_simulated ${PROJECT_NAME}_ros
      ${asv_simulation_LIBRARIES} ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
    target_compile_definitions(test_${PROJECT_NAME}_simulated PRIVATE ${ASV_LASER_TEST_DEFS}
      SIMULATE_MISSION_EXE="${ASV_SIMULATE_MISSION_EXE}" POLE_EXPERIMENT_EXE="$<TARGET_FILE:pole_experiment>"
      ASV_SIM_SCENARIO_DIR="${ASV_SIM_SCENARIO_DIR}")
    add_dependencies(test_${PROJECT_NAME}_simulated pole_experiment)
    if(TARGET simulate_mission)
      add_dependencies(test_${PROJECT_NAME}_simulated simulate_mission)
    endif()
  endif()

  add_rostest_gtest(test_${PROJECT_NAME}_nodelet test/assembler_nodelet.test
    test/test_assembler_nodelet.cpp)
  target_link_libraries(test_${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES}
    ${GTEST_LIBRARIES})
  target_compile_definitions(test_${PROJECT_NAME}_nodelet PRIVATE ${ASV_LASER_TEST_DEFS})
  add_rostest(test/assembler_node.test DEPENDENCIES test_${PROJECT_NAME}_nodelet assembler_node)
endif()
