cmake_minimum_required(VERSION 3.10)
project(asv_map_anchoring)

find_package(catkin REQUIRED COMPONENTS asv_common asv_evaluation)
find_package(Eigen3 REQUIRED)
# Ceres 1.14 (Noetic) and 2.1 (Debian 12) both install a CMake config; only APIs present in both
# are used (AutoDiffCostFunction, Problem, Solver, Covariance with default options).
find_package(Ceres REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS asv_common
  DEPENDS CERES EIGEN3
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${CERES_INCLUDE_DIRS})

# ROS-free core: parameters, the smoother (split so that the Ceres-heavy unit stays alone),
# the anchor sidecar file and the session text formats.
add_library(${PROJECT_NAME}
  src/anchor_file.cpp
  src/anchor_smoother.cpp
  src/params.cpp
  src/session_io.cpp
)
target_link_libraries(${PROJECT_NAME} ${CERES_LIBRARIES} ${asv_common_LIBRARIES})

# The command line tool (no ROS master): TUM/CSV in, anchor file and offsets CSV out.
add_executable(anchor_session src/tools/anchor_session.cpp)
target_link_libraries(anchor_session ${PROJECT_NAME} ${catkin_LIBRARIES})
target_compile_definitions(anchor_session PRIVATE
  ASV_MAP_ANCHORING_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

catkin_install_python(PROGRAMS scripts/plot_offsets.py scripts/anchoring_errors.py scripts/anchor_bound.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS anchor_session RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Timing lives in a benchmark executable (built, not registered as a test).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_${PROJECT_NAME} bench/bench_anchor_smoother.cpp)
  target_include_directories(bench_${PROJECT_NAME} PRIVATE test)
  target_link_libraries(bench_${PROJECT_NAME} ${PROJECT_NAME} benchmark::benchmark)
  target_compile_definitions(bench_${PROJECT_NAME} PRIVATE
    ASV_MAP_ANCHORING_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  install(TARGETS bench_${PROJECT_NAME} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "${PROJECT_NAME}: Google Benchmark not found (libbenchmark-dev); bench_${PROJECT_NAME} skipped")
endif()

if(CATKIN_ENABLE_TESTING)
  set(_config_def ASV_MAP_ANCHORING_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  catkin_add_gtest(test_gauss_markov test/test_gauss_markov.cpp)
  target_link_libraries(test_gauss_markov ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_gauss_markov)

  catkin_add_gtest(test_params_and_files test/test_params_and_files.cpp)
  target_link_libraries(test_params_and_files ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_params_and_files)
  target_compile_definitions(test_params_and_files PRIVATE ${_config_def})

  catkin_add_gtest(test_sessions test/test_sessions.cpp)
  target_link_libraries(test_sessions ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_sessions)
  target_compile_definitions(test_sessions PRIVATE ${_config_def})

  catkin_add_gtest(test_anchor_session_cli test/test_anchor_session_cli.cpp)
  target_link_libraries(test_anchor_session_cli ${PROJECT_NAME} ${catkin_LIBRARIES}
    ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_anchor_session_cli PRIVATE ${_config_def}
    ANCHOR_SESSION_EXECUTABLE="$<TARGET_FILE:anchor_session>"
    PLOT_OFFSETS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_offsets.py")
  add_dependencies(test_anchor_session_cli anchor_session)
endif()
