#!/usr/bin/env bash
# Installs stereoped's build dependencies from Debian 12 packages. Idempotent: installs only
# what is missing, and touches nothing when everything is there.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build lld   # Ninja and lld: the presets' generator, the linker
  libopencv-dev libopencv-contrib-dev libceres-dev libeigen3-dev libspdlog-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libpng-dev libjpeg62-turbo-dev zlib1g-dev   # io/image_codec.h decodes PNG and JPEG itself
  libdeflate-dev   # the fast path for 8-bit RGB PNGs (io/png_fast_path.h)
  libgtest-dev libbenchmark-dev
  libdlib-dev   # the tracker's one-to-one assignment (dlib's Hungarian method, header only)
  clang libclang-rt-14-dev   # the asan build and the libFuzzer targets (tests/fuzz/)
  clang-format clang-tidy python3   # the style gate (scripts/check_style.sh)
  python3-matplotlib   # the plots (data/plots/stereoped_plot.py)
  # ROS 1 bags (`run --bag`): rosbag_storage and the headers its headers include
  librosbag-dev libsensor-msgs-dev pluginlib-dev libclass-loader-dev librcpputils-dev
  librcutils-dev libament-index-cpp-dev
  # The ROS 1 node (stereoped_node; cv_bridge converts its images), and the ROS tools the
  # README's ROS commands and the node's tests use (ros-core: roscore, roslaunch, rostopic,
  # rosbag, rosout; the message classes rostopic echo prints the node's outputs with)
  libroscpp-dev libmessage-filters-dev libstd-msgs-dev libvisualization-msgs-dev libcv-bridge-dev
  python3-rosmaster ros-core python3-std-msgs python3-visualization-msgs
  # Batches (scripts/batch/): GNU parallel, and Slurm with munge (the batch/slurm test starts
  # a single-node Slurm of its own; nothing is started by installing)
  parallel slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
