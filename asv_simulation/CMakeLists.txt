cmake_minimum_required(VERSION 3.10)
project(asv_simulation)

find_package(catkin REQUIRED COMPONENTS
  asv_common asv_msgs geometry_msgs nav_msgs nodelet rosbag roscpp sensor_msgs std_msgs tf2_msgs
  tf2_ros)
find_package(Eigen3 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(benchmark QUIET)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS asv_common asv_msgs geometry_msgs nav_msgs nodelet rosbag roscpp sensor_msgs
    std_msgs tf2_msgs tf2_ros
  DEPENDS EIGEN3 GeographicLib
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${GeographicLib_INCLUDE_DIRS})

# ROS-free core: physics, environment, mission, sensors, scenarios. Small translation units.
add_library(${PROJECT_NAME}_core
  src/environment.cpp
  src/gps_model.cpp
  src/laser_model.cpp
  src/mission.cpp
  src/scenario.cpp
  src/sensor_models.cpp
  src/shore_scene.cpp
  src/simulator.cpp
  src/vessel_dynamics.cpp
  src/wave_field.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${asv_common_LIBRARIES} ${GeographicLib_LIBRARIES})

# ROS side: bag writer, the simulate_mission executable and the nodelet.
add_library(${PROJECT_NAME}_bag src/ros/bag_writer.cpp)
target_link_libraries(${PROJECT_NAME}_bag ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_bag ${catkin_EXPORTED_TARGETS})

add_executable(simulate_mission src/ros/simulate_mission.cpp)
target_link_libraries(simulate_mission ${PROJECT_NAME}_bag)

add_library(${PROJECT_NAME}_nodelets
  src/nodelets/ground_truth_tf_broadcaster_nodelet.cpp
  src/ros/ground_truth_tf_broadcaster.cpp
)
target_link_libraries(${PROJECT_NAME}_nodelets ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS})
# Installed here for the classic pluginlib; the function replaces it for the ament one.
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
asv_register_nodelet_plugins(XML nodelet_plugins.xml)

catkin_install_python(PROGRAMS scripts/plot_mission.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Timing lives in a benchmark, never in a test (built with the package, not registered as a test).
if(benchmark_FOUND)
  add_executable(bench_${PROJECT_NAME} bench/bench_simulation.cpp)
  set_target_properties(bench_${PROJECT_NAME} PROPERTIES OUTPUT_NAME bench_simulation)
  target_link_libraries(bench_${PROJECT_NAME} ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_definitions(bench_${PROJECT_NAME} PRIVATE
    ASV_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config/scenarios")
  install(TARGETS bench_${PROJECT_NAME} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "${PROJECT_NAME}: Google Benchmark (libbenchmark-dev) not found; bench_simulation is not built")
endif()

install(TARGETS ${PROJECT_NAME}_bag ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS simulate_mission RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(ASV_SCENARIO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config/scenarios)

  foreach(_test test_physics test_sensors test_frames test_config test_mission test_laser)
    catkin_add_gtest(${PROJECT_NAME}_${_test} test/${_test}.cpp)
    target_link_libraries(${PROJECT_NAME}_${_test} ${PROJECT_NAME}_core ${GTEST_MAIN_LIBRARIES})
    asv_sanitized_gtest(${PROJECT_NAME}_${_test})
    target_compile_definitions(${PROJECT_NAME}_${_test} PRIVATE ASV_SCENARIO_DIR="${ASV_SCENARIO_DIR}")
  endforeach()

  # TEST-ONLY linear Fossen mode against its analytic solutions.
  catkin_add_gtest(${PROJECT_NAME}_test_linear_fossen test/test_linear_fossen.cpp)
  target_link_libraries(${PROJECT_NAME}_test_linear_fossen ${PROJECT_NAME}_core ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(${PROJECT_NAME}_test_linear_fossen)
  target_compile_definitions(${PROJECT_NAME}_test_linear_fossen PRIVATE
    ASV_SCENARIO_DIR="${ASV_SCENARIO_DIR}" ASV_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test")

  catkin_add_gtest(${PROJECT_NAME}_test_bag_determinism test/test_bag_determinism.cpp)
  target_include_directories(${PROJECT_NAME}_test_bag_determinism PRIVATE src/ros)
  target_link_libraries(${PROJECT_NAME}_test_bag_determinism ${PROJECT_NAME}_bag ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_test_bag_determinism PRIVATE ASV_SCENARIO_DIR="${ASV_SCENARIO_DIR}")

  # Real recordings stay outside the package; ASV_SHARED_DIR overrides the default location.
  catkin_add_gtest(${PROJECT_NAME}_test_real_data test/test_real_data.cpp)
  target_link_libraries(${PROJECT_NAME}_test_real_data ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_test_real_data PRIVATE
    ASV_SHARED_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../shared")

  # A 20 s bag generated at build time, played back by rosbag play in a rostest.
  set(_test_bag ${CMAKE_CURRENT_BINARY_DIR}/windy_waves_20s.bag)
  add_custom_command(OUTPUT ${_test_bag}
    COMMAND simulate_mission --scenario ${ASV_SCENARIO_DIR}/windy_waves.yaml --output ${_test_bag}
      --duration 20
    DEPENDS simulate_mission ${PROJECT_NAME}_bag ${PROJECT_NAME}_core ${ASV_SCENARIO_DIR}/windy_waves.yaml
    COMMENT "${PROJECT_NAME}: simulating a 20 s test bag")
  add_custom_target(${PROJECT_NAME}_test_bag DEPENDS ${_test_bag})
  add_executable(test_bag_playback EXCLUDE_FROM_ALL test/test_bag_playback.cpp)
  target_link_libraries(test_bag_playback ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(test_bag_playback ${PROJECT_NAME}_test_bag ${catkin_EXPORTED_TARGETS})
  add_dependencies(tests test_bag_playback)
  add_rostest(test/bag_playback.test ARGS bag:=${_test_bag} DEPENDENCIES test_bag_playback)

  add_rostest_gtest(test_ground_truth_tf test/ground_truth_tf.test test/test_ground_truth_tf.cpp)
  target_link_libraries(test_ground_truth_tf ${catkin_LIBRARIES})
  add_dependencies(test_ground_truth_tf ${PROJECT_NAME}_nodelets)
endif()
