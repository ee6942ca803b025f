cmake_minimum_required(VERSION 3.10)
project(asv_map_maintenance)

find_package(catkin REQUIRED COMPONENTS
  asv_common geometry_msgs message_generation nav_msgs nodelet pluginlib roscpp sensor_msgs std_srvs
  tf2 tf2_eigen tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(benchmark REQUIRED)
# Registration, normals, the k-d tree build and the P(dynamic) update run on all cores
# (src/parallel.cpp: a pool of std::threads).
find_package(Threads REQUIRED)

add_service_files(FILES
  CorrectPose.srv
  GetBoundedMap.srv
  MapFile.srv
  SetMode.srv
)
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS asv_common geometry_msgs message_runtime nav_msgs nodelet pluginlib roscpp
    sensor_msgs std_srvs tf2 tf2_eigen tf2_ros
  DEPENDS EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

# --- ROS-free core (never includes a ROS header; links only asv_config of asv_common) ----------
add_library(${PROJECT_NAME}_core
  src/change_report.cpp
  src/dynamic_probability.cpp
  src/icp_registration.cpp
  src/kd_tree.cpp
  src/map_io.cpp
  src/map_maintainer.cpp
  src/parallel.cpp
  src/params.cpp
  src/point_filters.cpp
  src/point_map.cpp
  src/session_pose_graph.cpp
  src/text_cloud_io.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${asv_common_LIBRARIES} Threads::Threads)

# --- ROS wrappers --------------------------------------------------------------------------------
# PointCloud2 <-> core types, exported for the headless bag processor.
add_library(${PROJECT_NAME}_ros src/ros/cloud_conversion.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelet
  src/nodelets/map_maintenance_nodelet.cpp
  src/ros/map_maintenance_ros.cpp
)
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

add_executable(map_maintenance_node src/nodelets/map_maintenance_node.cpp)
target_link_libraries(map_maintenance_node ${catkin_LIBRARIES})

# Installed here for the classic pluginlib; for the ament one the function below installs its
# rewritten copy afterwards, which replaces this one.
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
asv_register_nodelet_plugins(XML nodelet_plugins.xml)

add_executable(map_change_report src/tools/map_change_report.cpp)
target_link_libraries(map_change_report ${PROJECT_NAME}_core)

# --- benchmark (built by the normal build, not a test) -------------------------------------------
add_executable(bench_${PROJECT_NAME} bench/bench_map_maintenance.cpp test/test_scenes.cpp)
target_include_directories(bench_${PROJECT_NAME} PRIVATE test)
target_link_libraries(bench_${PROJECT_NAME} ${PROJECT_NAME}_core benchmark::benchmark)
target_compile_definitions(bench_${PROJECT_NAME} PRIVATE
  ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared"
  ASV_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Scaling series 10k..10M map points (registration, P(dynamic) update, peak memory; each size in
# a fresh child process), table + CSV; plotted by scripts/plot_scaling.py. Not a test.
add_executable(bench_${PROJECT_NAME}_scaling bench/bench_map_scaling.cpp test/test_scenes.cpp)
target_include_directories(bench_${PROJECT_NAME}_scaling PRIVATE test)
target_link_libraries(bench_${PROJECT_NAME}_scaling ${PROJECT_NAME}_core benchmark::benchmark)
target_compile_definitions(bench_${PROJECT_NAME}_scaling PRIVATE
  ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared")

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS bench_${PROJECT_NAME} bench_${PROJECT_NAME}_scaling map_change_report
  map_maintenance_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/plot_scaling.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# --- tests ---------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Real recordings stay outside the package; ASV_SHARED_DIR overrides this default at run time.
  set(ASV_TEST_DEFINITIONS
    ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared"
    ASV_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  foreach(_test test_kd_tree test_icp_synthetic test_icp_real test_dynamic test_map_io test_config
      test_maintainer test_dynamic_reuse test_dynamic_nearest test_pose_graph test_thread_count)
    catkin_add_gtest(${PROJECT_NAME}_${_test} test/${_test}.cpp test/test_scenes.cpp)
    target_link_libraries(${PROJECT_NAME}_${_test} ${PROJECT_NAME}_core ${GTEST_MAIN_LIBRARIES})
    asv_sanitized_gtest(${PROJECT_NAME}_${_test})
    target_compile_definitions(${PROJECT_NAME}_${_test} PRIVATE ${ASV_TEST_DEFINITIONS})
  endforeach()

  # A writer SIGKILLed mid-save, orphaned temporaries, every truncation and header bit flip.
  catkin_add_gtest(${PROJECT_NAME}_test_map_io_kill test/test_map_io_kill.cpp)
  target_link_libraries(${PROJECT_NAME}_test_map_io_kill ${PROJECT_NAME}_core
    ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(${PROJECT_NAME}_test_map_io_kill)

  # Two sessions months apart on the simulator: missions written by asv_simulation's
  # simulate_mission, sweeps assembled by asv_laser_assembler's assemble_bag (test dependencies,
  # used through their commands and messages), truth from the simulator's scene (asv_simulation_core,
  # linked in this test only).
  find_package(asv_simulation REQUIRED)
  find_package(asv_laser_assembler REQUIRED)
  find_package(rosbag REQUIRED)
  find_package(yaml-cpp REQUIRED)
  asv_workspace_program(ASV_SIMULATE_MISSION_EXE simulate_mission asv_simulation)
  asv_workspace_program(ASV_ASSEMBLE_BAG_EXE assemble_bag asv_laser_assembler)
  if(asv_simulation_SOURCE_PREFIX)
    set(ASV_SIM_SCENARIO_DIR ${asv_simulation_SOURCE_PREFIX}/config/scenarios)
  else()
    set(ASV_SIM_SCENARIO_DIR ${asv_simulation_PREFIX}/share/asv_simulation/config/scenarios)
  endif()
  if(asv_laser_assembler_SOURCE_PREFIX)
    set(ASV_ASSEMBLER_CONFIG ${asv_laser_assembler_SOURCE_PREFIX}/config/assembler.yaml)
  else()
    set(ASV_ASSEMBLER_CONFIG ${asv_laser_assembler_PREFIX}/share/asv_laser_assembler/config/assembler.yaml)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_test_sessions_simulated test/test_sessions_simulated.cpp)
  target_include_directories(${PROJECT_NAME}_test_sessions_simulated SYSTEM PRIVATE
    ${asv_simulation_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(${PROJECT_NAME}_test_sessions_simulated ${PROJECT_NAME}_ros
    ${asv_simulation_LIBRARIES} ${rosbag_LIBRARIES} ${catkin_LIBRARIES} ${YAML_CPP_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_test_sessions_simulated PRIVATE ${ASV_TEST_DEFINITIONS}
    SIMULATE_MISSION_EXE="${ASV_SIMULATE_MISSION_EXE}" ASSEMBLE_BAG_EXE="${ASV_ASSEMBLE_BAG_EXE}"
    ASV_SIM_SCENARIO_DIR="${ASV_SIM_SCENARIO_DIR}" ASV_ASSEMBLER_CONFIG="${ASV_ASSEMBLER_CONFIG}")
  foreach(_exe simulate_mission assemble_bag)
    if(TARGET ${_exe})
      add_dependencies(${PROJECT_NAME}_test_sessions_simulated ${_exe})
    endif()
  endforeach()

  add_rostest_gtest(test_map_maintenance_ros test/map_maintenance_ros.test
    test/test_map_maintenance_ros.cpp test/test_scenes.cpp)
  target_link_libraries(test_map_maintenance_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES}
    ${GTEST_LIBRARIES})
  target_compile_definitions(test_map_maintenance_ros PRIVATE ${ASV_TEST_DEFINITIONS})
  add_dependencies(test_map_maintenance_ros ${PROJECT_NAME}_generate_messages_cpp
    ${PROJECT_NAME}_nodelet map_maintenance_node)
endif()
