cmake_minimum_required(VERSION 3.10)
project(asv_evaluation)

find_package(catkin REQUIRED COMPONENTS asv_common)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  DEPENDS EIGEN3
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIR})

add_library(${PROJECT_NAME} src/file_io.cpp src/metrics.cpp src/report.cpp src/statistics.cpp
  src/trajectory.cpp)

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_statistics test/test_statistics.cpp)
  target_link_libraries(test_statistics ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_metrics test/test_metrics.cpp)
  target_link_libraries(test_metrics ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
endif()
