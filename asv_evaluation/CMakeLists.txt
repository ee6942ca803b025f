cmake_minimum_required(VERSION 3.10)
project(asv_evaluation)

find_package(catkin REQUIRED COMPONENTS asv_common geometry_msgs nav_msgs rosbag sensor_msgs
  tf2_msgs)
find_package(Eigen3 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME} ${PROJECT_NAME}_ros
  CATKIN_DEPENDS geometry_msgs nav_msgs rosbag sensor_msgs tf2_msgs
  DEPENDS EIGEN3
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIR})

add_library(${PROJECT_NAME} src/file_io.cpp src/metrics.cpp src/report.cpp src/statistics.cpp
  src/trajectory.cpp)
target_link_libraries(${PROJECT_NAME} ${asv_common_LIBRARIES})

# ROS side: message conversions and the bag reader. The core above holds every metric.
add_library(${PROJECT_NAME}_ros src/ros/conversions.cpp)
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_executable(evaluate src/ros/evaluate_bag.cpp)
target_include_directories(evaluate SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(evaluate ${PROJECT_NAME}_ros ${catkin_LIBRARIES} ${GeographicLib_LIBRARIES})

catkin_install_python(PROGRAMS scripts/plot_evaluation.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_ros evaluate
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_statistics test/test_statistics.cpp)
  target_link_libraries(test_statistics ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_statistics)
  catkin_add_gtest(test_metrics test/test_metrics.cpp)
  target_link_libraries(test_metrics ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_metrics)
  catkin_add_gtest(test_evaluate_bag test/test_evaluate_bag.cpp)
  target_include_directories(test_evaluate_bag SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(test_evaluate_bag ${PROJECT_NAME} ${catkin_LIBRARIES}
    ${GeographicLib_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_evaluate_bag PRIVATE EVALUATE_EXECUTABLE="$<TARGET_FILE:evaluate>")
  add_dependencies(test_evaluate_bag evaluate)
endif()
