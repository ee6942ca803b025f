cmake_minimum_required(VERSION 3.10)
project(asv_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(FILES
  CompassHeading.msg
  EncoderAngle.msg
  EstimatorStatus.msg
  SensorStatus.msg
  ThrusterCommand.msg
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
