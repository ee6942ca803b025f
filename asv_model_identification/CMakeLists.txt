cmake_minimum_required(VERSION 3.10)
project(asv_model_identification)

find_package(catkin REQUIRED COMPONENTS asv_common asv_estimation asv_msgs nav_msgs rosbag)
find_package(Eigen3 REQUIRED)
# Ceres 1.14 (Noetic) and 2.1 (Debian 12) both install a CMake config; only 1.14 APIs are used.
find_package(Ceres REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS asv_common asv_estimation asv_msgs nav_msgs rosbag
  DEPENDS CERES EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${CERES_INCLUDE_DIRS})

# ROS-free core: the templated model, windows and Ceres problem, options, YAML output.
add_library(${PROJECT_NAME}
  src/fossen_model.cpp
  src/identifier.cpp
  src/model_yaml.cpp
  src/options.cpp
  src/recording.cpp
)
# The identifier needs only the estimators' ROS-free core (in one workspace its target; installed,
# the exported libraries).
if(TARGET asv_estimation_core)
  set(_asv_estimation_core asv_estimation_core)
else()
  set(_asv_estimation_core ${asv_estimation_LIBRARIES})
endif()
target_link_libraries(${PROJECT_NAME} ${CERES_LIBRARIES} ${_asv_estimation_core}
  ${asv_common_LIBRARIES})

# ROS side: bag reader and the identify_model command.
add_library(${PROJECT_NAME}_bag src/ros/bag_recording.cpp)
target_link_libraries(${PROJECT_NAME}_bag ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_bag ${catkin_EXPORTED_TARGETS})

# asv_estimation's shipped configs (default prior of identify_model): source or installed share.
if(asv_estimation_SOURCE_PREFIX)
  set(ASV_ESTIMATION_CONFIG_DIR ${asv_estimation_SOURCE_PREFIX}/config)
else()
  set(ASV_ESTIMATION_CONFIG_DIR ${asv_estimation_PREFIX}/share/asv_estimation/config)
endif()

add_executable(identify_model src/ros/identify_model.cpp)
target_link_libraries(identify_model ${PROJECT_NAME}_bag)
# Defaults of --config and --base-config (both overridable on the command line).
target_compile_definitions(identify_model PRIVATE
  ASV_MODEL_IDENTIFICATION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
  ASV_ESTIMATION_CONFIG_DIR="${ASV_ESTIMATION_CONFIG_DIR}")

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_bag
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS identify_model RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Timing lives in a benchmark executable (built, not registered as a test).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_${PROJECT_NAME} bench/bench_identification.cpp)
  target_link_libraries(bench_${PROJECT_NAME} ${PROJECT_NAME} benchmark::benchmark)
  install(TARGETS bench_${PROJECT_NAME} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "${PROJECT_NAME}: Google Benchmark not found (libbenchmark-dev); bench_${PROJECT_NAME} skipped")
endif()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_fossen_model test/test_fossen_model.cpp)
  target_link_libraries(test_fossen_model ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_fossen_model)
  target_compile_definitions(test_fossen_model PRIVATE
    ASV_ESTIMATION_CONFIG_DIR="${ASV_ESTIMATION_CONFIG_DIR}"
    ASV_MODEL_IDENTIFICATION_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

  # The one vessel model (asv_estimation/vessel_model.h) against frozen copies of the old
  # equations, in double and in Ceres jets.
  catkin_add_gtest(test_vessel_model test/test_vessel_model.cpp)
  target_link_libraries(test_vessel_model ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_vessel_model)

  catkin_add_gtest(test_identifier test/test_identifier.cpp)
  target_link_libraries(test_identifier ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_identifier)
endif()

# Bags written at test time by asv_simulation's simulate_mission (TEST-ONLY linear Fossen mode);
# its scenario lives in asv_simulation's source tree (test/linear_fossen.yaml).
if(CATKIN_ENABLE_TESTING)
  find_package(asv_simulation QUIET)
  find_package(asv_evaluation QUIET)
  asv_workspace_program(ASV_SIMULATE_MISSION_EXE simulate_mission asv_simulation)
  if(asv_simulation_FOUND AND asv_evaluation_FOUND AND asv_simulation_SOURCE_PREFIX
     AND ASV_SIMULATE_MISSION_EXE)
    find_package(tf2_msgs REQUIRED)
    find_package(sensor_msgs REQUIRED)
    catkin_add_gtest(test_identify_bags test/test_identify_bags.cpp)
    target_include_directories(test_identify_bags PRIVATE src/ros)
    target_include_directories(test_identify_bags SYSTEM PRIVATE ${asv_evaluation_INCLUDE_DIRS}
      ${asv_simulation_INCLUDE_DIRS} ${tf2_msgs_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS})
    target_link_libraries(test_identify_bags ${PROJECT_NAME}_bag ${asv_evaluation_LIBRARIES}
      ${asv_simulation_LIBRARIES} ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
    add_dependencies(test_identify_bags identify_model)
    if(TARGET simulate_mission)
      add_dependencies(test_identify_bags simulate_mission)
    endif()
    target_compile_definitions(test_identify_bags PRIVATE
      ASV_SIMULATE_MISSION="${ASV_SIMULATE_MISSION_EXE}"
      ASV_IDENTIFY_MODEL="$<TARGET_FILE:identify_model>"
      ASV_LINEAR_SCENARIO="${asv_simulation_SOURCE_PREFIX}/test/linear_fossen.yaml"
      ASV_ESTIMATION_CONFIG_DIR="${ASV_ESTIMATION_CONFIG_DIR}")
  else()
    message(WARNING "${PROJECT_NAME}: asv_simulation (source tree, simulate_mission) or "
      "asv_evaluation not found: test_identify_bags is not built")
  endif()
endif()
