cmake_minimum_required(VERSION 3.10)
project(asv_common)

find_package(catkin REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES asv_config asv_files asv_number_format
  CFG_EXTRAS asv_compile_options.cmake asv_nodelet_plugins.cmake asv_workspace_programs.cmake
)
catkin_add_env_hooks(50.ament_prefix_path SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)

include(cmake/asv_compile_options.cmake)

add_library(asv_config src/strict_config.cpp)
target_include_directories(asv_config PUBLIC include)
target_include_directories(asv_config SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(asv_config ${YAML_CPP_LIBRARIES})

# The one atomic file writer of the stack (POSIX only).
add_library(asv_files src/atomic_file.cpp)
target_include_directories(asv_files PUBLIC include)

# Text of doubles byte-identical to printf's %.*g without printf (the large CSV and TUM writers).
add_library(asv_number_format src/number_format.cpp)
target_include_directories(asv_number_format PUBLIC include)

# Timing lives in a benchmark executable (built, not registered as a test).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_${PROJECT_NAME} bench/bench_number_format.cpp)
  target_link_libraries(bench_${PROJECT_NAME} asv_number_format benchmark::benchmark)
  install(TARGETS bench_${PROJECT_NAME} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "${PROJECT_NAME}: Google Benchmark not found (libbenchmark-dev); bench_${PROJECT_NAME} skipped")
endif()

install(TARGETS asv_config asv_files asv_number_format
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_strict_config test/test_strict_config.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(test_strict_config asv_config ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_strict_config)
  catkin_add_gtest(test_atomic_file test/test_atomic_file.cpp)
  target_link_libraries(test_atomic_file asv_files ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_atomic_file)
  catkin_add_gtest(test_number_format test/test_number_format.cpp)
  target_link_libraries(test_number_format asv_number_format ${GTEST_MAIN_LIBRARIES})
  asv_sanitized_gtest(test_number_format)
endif()
