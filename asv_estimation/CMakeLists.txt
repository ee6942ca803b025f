cmake_minimum_required(VERSION 3.10)
project(asv_estimation)

set(ASV_ESTIMATION_ROS_DEPS
  asv_msgs diagnostic_msgs diagnostic_updater geometry_msgs nav_msgs nodelet roscpp sensor_msgs
  tf2 tf2_msgs tf2_ros)
find_package(catkin REQUIRED COMPONENTS asv_common ${ASV_ESTIMATION_ROS_DEPS})
find_package(Eigen3 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PROJ REQUIRED proj)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS asv_common ${ASV_ESTIMATION_ROS_DEPS}
  DEPENDS EIGEN3 GeographicLib
)

# ROS-free core: the three filters, their front end and the geodesy.
add_library(${PROJECT_NAME}_core
  src/boat_model.cpp
  src/estimator.cpp
  src/geodesy.cpp
  src/heading_alignment.cpp
  src/ic_filter.cpp
  src/mb3d_filter.cpp
  src/mbcf_filter.cpp
  src/params.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_include_directories(${PROJECT_NAME}_core SYSTEM PUBLIC
  ${EIGEN3_INCLUDE_DIR})
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE
  ${GeographicLib_INCLUDE_DIRS} ${PROJ_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
# The core needs only asv_config (StrictConfig) of the catkin libraries: it stays ROS-free.
target_link_libraries(${PROJECT_NAME}_core ${GeographicLib_LIBRARIES} ${PROJ_LIBRARIES}
  ${asv_common_LIBRARIES})

# ROS wrappers: one instantiation unit per filter, thin nodelet and node shells.
# EstimatorAdapter and StaticMounts (include/asv_estimation/ros/) are exported: the headless bag
# processor drives the same message-to-estimate code as the nodelets.
add_library(${PROJECT_NAME}_ros
  src/ros/estimator_adapter.cpp
  src/ros/estimator_diagnostics.cpp
  src/ros/ros_conversions.cpp
  src/ros/static_mounts.cpp
  src/ros/wrapper_ic.cpp
  src/ros/wrapper_mb3d.cpp
  src/ros/wrapper_mbcf.cpp
)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelets
  src/nodelets/ic_nodelet.cpp
  src/nodelets/mb3d_nodelet.cpp
  src/nodelets/mbcf_nodelet.cpp
)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
asv_register_nodelet_plugins(XML nodelet_plugins.xml)

foreach(_filter ic mb3d mbcf)
  add_executable(${_filter}_node src/nodes/${_filter}_node.cpp)
  target_include_directories(${_filter}_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${_filter}_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
endforeach()

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ic_node mb3d_node mbcf_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Timing lives in a benchmark executable (built, not registered as a test).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_${PROJECT_NAME} bench/bench_estimation.cpp)
  target_link_libraries(bench_${PROJECT_NAME} ${PROJECT_NAME}_core benchmark::benchmark)
  install(TARGETS bench_${PROJECT_NAME} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "${PROJECT_NAME}: Google Benchmark not found (libbenchmark-dev); bench_${PROJECT_NAME} skipped")
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  foreach(_test test_jacobians test_filters test_frontend test_frames_geodesy test_map_fixes
      test_model_propagation)
    catkin_add_gtest(${_test} test/${_test}.cpp)
    target_link_libraries(${_test} ${PROJECT_NAME}_core ${GTEST_MAIN_LIBRARIES})
    asv_sanitized_gtest(${_test})
    target_compile_definitions(${_test} PRIVATE
      ASV_ESTIMATION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  endforeach()

  catkin_add_gtest(test_ros_conversions test/test_ros_conversions.cpp)
  target_include_directories(test_ros_conversions SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_ros_conversions ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})

  # Bad-input matrix through EstimatorAdapter with the shipped configs (messages written with
  # GeographicLib from the synthetic truth).
  catkin_add_gtest(test_bad_input test/test_bad_input.cpp)
  target_include_directories(test_bad_input SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
    ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(test_bad_input ${PROJECT_NAME}_ros ${GeographicLib_LIBRARIES}
    ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_bad_input PRIVATE
    ASV_ESTIMATION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

  # Real recordings stay in the shared folder (ASV_SHARED_DIR overrides at run time).
  find_package(rosbag REQUIRED)
  catkin_add_gtest(test_real_data test/test_real_data.cpp)
  target_include_directories(test_real_data SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS})
  target_link_libraries(test_real_data ${PROJECT_NAME}_ros ${rosbag_LIBRARIES} ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_real_data PRIVATE
    ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared")

  # Regression of the paper's figures, driven through EstimatorAdapter like the nodelets:
  # simulate_mission bags (asv_simulation) and the Husky recording, metrics from asv_evaluation.
  find_package(asv_evaluation REQUIRED)
  foreach(_test test_regression_sim test_regression_real)
    catkin_add_gtest(${_test} test/${_test}.cpp)
    target_include_directories(${_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
      ${rosbag_INCLUDE_DIRS} ${asv_evaluation_INCLUDE_DIRS})
    target_link_libraries(${_test} ${PROJECT_NAME}_ros ${asv_evaluation_LIBRARIES}
      ${rosbag_LIBRARIES} ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
    target_compile_definitions(${_test} PRIVATE
      ASV_ESTIMATION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
      ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared")
  endforeach()
  # simulate_mission from the shared devel space (ASV_SIMULATE_MISSION overrides; rosrun otherwise).
  target_compile_definitions(test_regression_sim PRIVATE
    ASV_SIMULATE_MISSION_DEVEL="${CATKIN_DEVEL_PREFIX}/lib/asv_simulation/simulate_mission"
    ASV_WINDY_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/../asv_simulation/config/scenarios/windy_waves.yaml")

  # Sensor faults on the simulated windy mission (asv_simulation's library in memory).
  find_package(asv_simulation REQUIRED)
  catkin_add_gtest(test_sensor_faults test/test_sensor_faults.cpp)
  target_include_directories(test_sensor_faults SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
    ${asv_simulation_INCLUDE_DIRS})
  target_link_libraries(test_sensor_faults ${PROJECT_NAME}_ros ${asv_simulation_LIBRARIES}
    ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_sensor_faults PRIVATE
    ASV_ESTIMATION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
    ASV_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../asv_simulation/config/scenarios")

  add_rostest_gtest(test_estimators_ros test/estimators.test test/test_estimators_ros.cpp)
  target_include_directories(test_estimators_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_estimators_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(test_estimators_ros ${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
endif()
