#!/usr/bin/env bash
# Installs the Debian 12 packages the stack needs, only those not yet installed.
# Runs as root or through sudo. On Ubuntu 20.04 + Noetic use rosdep instead (see README).
set -euo pipefail
packages=(
  # build and ROS 1 core (Debian's ROS 1 packages, Noetic level)
  build-essential cmake catkin python3-catkin-pkg ros-core-dev ros-message-generation
  ros-message-runtime python3-rostest librostest-dev librosbag-dev python3-rosbag
  python3-roslaunch libgtest-dev
  # nodelets, TF, messages
  libnodeletlib-dev libnodelet-dev libnodeletlib-tools libtf2-ros-dev libtf2-eigen-dev
  libtf2-geometry-msgs-dev libtf2-sensor-msgs-dev tf2-tools libsensor-msgs-dev
  libgeometry-msgs-dev libnav-msgs-dev libmessage-filters-dev liblaser-geometry-dev
  libdiagnostic-updater-dev ros-robot-state-publisher rosbash python3-nose libstd-srvs-dev
  # Python modules of the types the nodes publish and offer (nodelet: the manager's list/load),
  # for rostopic echo, rosservice call and rosrun tf2_tools echo.py; the C++ packages above do
  # not bring them
  python3-std-msgs python3-geometry-msgs python3-sensor-msgs python3-nav-msgs
  python3-diagnostic-msgs python3-std-srvs python3-tf2-msgs python3-tf2-ros python3-rosgraph-msgs
  python3-nodelet
  # algorithms
  libeigen3-dev libpcl-dev libpcl-conversions-dev libpcl-ros-dev libceres-dev
  libgeographiclib-dev libproj-dev proj-bin libopencv-dev libyaml-cpp-dev
  # many bags at once (tools/process_bags.sh)
  parallel
  # evaluation, plots, benchmarks, lint
  python3-numpy python3-matplotlib python3-scipy python3-yaml libbenchmark-dev catkin-lint
  clang-format
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
