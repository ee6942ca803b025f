cmake_minimum_required(VERSION 3.10)
project(asv_map_maintenance)

find_package(catkin REQUIRED COMPONENTS
  asv_common geometry_msgs message_generation nav_msgs nodelet pluginlib roscpp sensor_msgs std_srvs
  tf2 tf2_eigen tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(benchmark REQUIRED)

add_service_files(FILES
  CorrectPose.srv
  GetBoundedMap.srv
  MapFile.srv
  SetMode.srv
)
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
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
  src/params.cpp
  src/point_filters.cpp
  src/point_map.cpp
  src/text_cloud_io.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${asv_common_LIBRARIES})

# --- ROS wrappers --------------------------------------------------------------------------------
add_library(${PROJECT_NAME}_nodelet
  src/nodelets/map_maintenance_nodelet.cpp
  src/ros/cloud_conversion.cpp
  src/ros/map_maintenance_ros.cpp
)
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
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

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS bench_${PROJECT_NAME} map_change_report map_maintenance_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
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
      test_maintainer)
    catkin_add_gtest(${PROJECT_NAME}_${_test} test/${_test}.cpp test/test_scenes.cpp)
    target_link_libraries(${PROJECT_NAME}_${_test} ${PROJECT_NAME}_core ${GTEST_MAIN_LIBRARIES})
    target_compile_definitions(${PROJECT_NAME}_${_test} PRIVATE ${ASV_TEST_DEFINITIONS})
  endforeach()

  add_rostest_gtest(test_map_maintenance_ros test/map_maintenance_ros.test
    test/test_map_maintenance_ros.cpp test/test_scenes.cpp)
  target_link_libraries(test_map_maintenance_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES}
    ${GTEST_LIBRARIES})
  target_compile_definitions(test_map_maintenance_ros PRIVATE ${ASV_TEST_DEFINITIONS})
  add_dependencies(test_map_maintenance_ros ${PROJECT_NAME}_generate_messages_cpp
    ${PROJECT_NAME}_nodelet map_maintenance_node)
endif()
