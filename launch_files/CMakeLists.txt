cmake_minimum_required(VERSION 3.10)
project(launch_files)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY launch urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  # Every shipped launch file must parse and name only packages and arguments that exist.
  roslaunch_add_file_check(launch/boat.launch)
  roslaunch_add_file_check(launch/boat.launch estimator:=all)
  roslaunch_add_file_check(launch/boat.launch estimator:=all use_sim_time:=true
    imu_topic:=/xsens/imu gps_topic:=/ublox/fix compass_topic:=/hdg thrusters_topic:=/cmd
    scan_topic:=/hokuyo/scan encoder_topic:=/hokuyo/nod)
  roslaunch_add_file_check(launch/boat.launch map_feedback:=true)
  roslaunch_add_file_check(launch/boat.launch estimator:=all map_feedback:=true)
  roslaunch_add_file_check(launch/vessel_description.launch)
  roslaunch_add_file_check(launch/replay_bag.launch bag:=/tmp/none.bag)
  foreach(filter ic mb3d mbcf)
    roslaunch_add_file_check(launch/replay_${filter}.launch bag:=/tmp/none.bag)
  endforeach()
  # The one vessel description: asv.urdf holds the mountings the paper boat's scenarios simulate.
  add_test(NAME vessel_description
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/check_vessel_description.py
            ${CMAKE_CURRENT_SOURCE_DIR}/..)
  # Every dependency of every package.xml of the repository is one of its packages or a key of
  # tools/rosdep_keys.txt (checked against ros/rosdistro), so that rosdep install resolves them.
  add_test(NAME rosdep_keys
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/../tools/check_rosdep_keys.py
            ${CMAKE_CURRENT_SOURCE_DIR}/..)
endif()
