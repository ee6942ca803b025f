cmake_minimum_required(VERSION 3.10)
project(asv_evaluation)

find_package(catkin REQUIRED COMPONENTS asv_common)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES asv_evaluation
  DEPENDS EIGEN3
)

add_library(asv_evaluation src/trajectory.cpp src/metrics.cpp src/statistics.cpp src/file_io.cpp)
target_include_directories(asv_evaluation PUBLIC include)
target_include_directories(asv_evaluation SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})

install(TARGETS asv_evaluation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_statistics test/test_statistics.cpp)
  target_link_libraries(test_statistics asv_evaluation ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_metrics test/test_metrics.cpp)
  target_link_libraries(test_metrics asv_evaluation ${GTEST_MAIN_LIBRARIES})
endif()
