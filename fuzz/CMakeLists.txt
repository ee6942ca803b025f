# Standalone libFuzzer build (not a catkin package, see CATKIN_IGNORE). Compiles the needed core
# sources of each package straight into the fuzz binaries:
#   CC=clang CXX=clang++ cmake -S fuzz -B /tmp/fuzz_build && cmake --build /tmp/fuzz_build
cmake_minimum_required(VERSION 3.16)
project(asv_fuzz CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer targets need clang++ (CXX=clang++)")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

get_filename_component(REPO ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(SAN_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer
              -fno-sanitize-recover=undefined)

function(asv_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;INCLUDES" ${ARGN})
  add_executable(${name} ${name}.cpp ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${F_INCLUDES} ${REPO}/devel/include)
  target_compile_options(${name} PRIVATE ${SAN_FLAGS} -g)
  target_link_options(${name} PRIVATE ${SAN_FLAGS})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen yaml-cpp)
endfunction()

asv_fuzzer(fuzz_map_io
  SOURCES ${REPO}/asv_map_maintenance/src/map_io.cpp ${REPO}/asv_map_maintenance/src/point_map.cpp
          ${REPO}/asv_map_maintenance/src/kd_tree.cpp
          ${REPO}/asv_map_maintenance/src/point_filters.cpp
  INCLUDES ${REPO}/asv_map_maintenance/include ${REPO}/asv_common/include)

file(GLOB SIM_SOURCES ${REPO}/asv_simulation/src/*.cpp)
find_library(GEOGRAPHICLIB NAMES Geographic GeographicLib REQUIRED)
asv_fuzzer(fuzz_config
  SOURCES ${REPO}/asv_common/src/strict_config.cpp ${REPO}/asv_estimation/src/params.cpp
          ${SIM_SOURCES}
  INCLUDES ${REPO}/asv_common/include ${REPO}/asv_estimation/include
           ${REPO}/asv_simulation/include)
target_link_libraries(fuzz_config PRIVATE ${GEOGRAPHICLIB})

asv_fuzzer(fuzz_laser_assembler
  SOURCES ${REPO}/asv_laser_assembler/src/laser_assembler.cpp
          ${REPO}/asv_laser_assembler/src/time_buffers.cpp
          ${REPO}/asv_laser_assembler/src/assembler_config.cpp
          ${REPO}/asv_common/src/strict_config.cpp
  INCLUDES ${REPO}/asv_laser_assembler/include ${REPO}/asv_common/include)
