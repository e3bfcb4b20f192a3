#!/usr/bin/env bash
# Installs stereoped's dependencies from Debian 12 packages, one set per need:
#   core   build the detector in Release and run it (what scripts/run_default.sh needs)
#   ros    the ROS 1 bag source, the ROS 1 node and the ROS tools its tests and the README use
#   ros2   the ROS 2 node (stereoped_ros2_node) on Cyclone DDS and its IDL compiler
#   batch  GNU parallel, Slurm and munge (scripts/batch/ and the batch/ tests)
#   dev    the test suite, the benchmarks, the sanitizer and fuzzing builds, the style gate
#   all    every set (what scripts/test.sh and CI install)
# Usage: install_deps.sh [--dry-run] [SET...]   (no SET: all)
# Idempotent: installs only what is missing, and touches nothing when everything is there.
# --dry-run prints each package of the sets as `present` or `missing` and installs nothing.
# Exit codes: 0 done (or nothing to do), 2 a bad argument; apt-get's own on its failures.
set -euo pipefail

# The sets (read through `declare -n` below).
# shellcheck disable=SC2034
core=(
  build-essential cmake pkg-config ninja-build   # the compiler; Ninja is the presets' generator
  lld   # the linker the build uses when the compiler accepts it (STEREOPED_FAST_BUILD)
  libopencv-dev libopencv-contrib-dev   # contrib: ximgproc (the wls hole filling)
  libceres-dev libeigen3-dev libspdlog-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libpng-dev libjpeg62-turbo-dev zlib1g-dev   # io/image_codec.h decodes PNG and JPEG itself
  libdeflate-dev   # the fast path for 8-bit RGB PNGs (io/png_fast_path.h)
  libdlib-dev   # the tracker's one-to-one assignment (dlib's Hungarian method, header only)
  # rosbag2 and ROS 1 bags (`run --bag`, no ROS install): the sqlite3 storage, the MCAP chunks'
  # zstd and lz4 (frame) compression, ROS 1 chunks' lz4 and bz2
  libsqlite3-dev libzstd-dev liblz4-dev libbz2-dev
)
# shellcheck disable=SC2034
ros=(
  # Writing ROS 1 bags (`convert --bag`, the tests' bags): rosbag_storage and the headers its
  # headers include
  librosbag-dev libsensor-msgs-dev pluginlib-dev libclass-loader-dev librcpputils-dev
  librcutils-dev libament-index-cpp-dev
  # The ROS 1 node (stereoped_node; cv_bridge converts its images)
  libroscpp-dev libmessage-filters-dev libstd-msgs-dev libvisualization-msgs-dev libcv-bridge-dev
  # The ROS tools the README's ROS commands and the node's tests use (ros-core: roscore,
  # roslaunch, rostopic, rosbag, rosout; the message classes rostopic echo prints with)
  python3-rosmaster ros-core python3-std-msgs python3-visualization-msgs
)
# shellcheck disable=SC2034
ros2=(
  # The ROS 2 node (stereoped_ros2_node): Cyclone DDS 0.10, one of ROS 2's Tier-1 middlewares
  # (rmw_cyclonedds_cpp), and idlc, which turns ros2_node/idl/ into C types at build time.
  # Debian packages no rclcpp: the node speaks ROS 2's names, types and QoS over DDS itself.
  cyclonedds-dev cyclonedds-tools
)
# shellcheck disable=SC2034
batch=(
  # GNU parallel, and Slurm with munge (the batch/slurm test starts a single-node Slurm of its
  # own; nothing is started by installing)
  parallel slurm-wlm munge
)
# shellcheck disable=SC2034
dev=(
  libgtest-dev libbenchmark-dev   # the test suite and the benchmarks (built when found)
  clang libclang-rt-14-dev   # the asan, tsan and fuzz presets and the libFuzzer targets
  clang-format clang-tidy python3   # the style gate (scripts/check_style.sh), the Python tests
  python3-matplotlib   # the plots of eval, compare and calibrate (data/plots/stereoped_plot.py)
)
sets=(core ros ros2 batch dev all)

usage() {
  echo "usage: install_deps.sh [--dry-run] [SET...]   SET: ${sets[*]} (default: all)"
}

dry_run=0
chosen=()
for arg in "$@"; do
  case $arg in
    --dry-run) dry_run=1 ;;
    -h | --help)
      usage
      exit 0
      ;;
    core | ros | ros2 | batch | dev) chosen+=("$arg") ;;
    all) chosen+=(core ros ros2 batch dev) ;;
    *)
      echo "install_deps: unknown set or option '$arg'; the sets are: ${sets[*]}" >&2
      usage >&2
      exit 2
      ;;
  esac
done
[ ${#chosen[@]} -gt 0 ] || chosen=(core ros ros2 batch dev)

# The chosen sets' packages, each once, in the sets' order.
packages=()
declare -A seen=()
for set in "${chosen[@]}"; do
  declare -n list="$set"
  for p in "${list[@]}"; do
    [ -n "${seen[$p]:-}" ] && continue
    seen[$p]=1
    packages+=("$p")
  done
  unset -n list
done

# One dpkg-query for all (it names only the packages it knows; the others are missing).
declare -A installed=()
while read -r name status; do
  [ "$status" = "install ok installed" ] && installed[${name%%:*}]=1
done < <(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2> /dev/null || true)
missing=()
for p in "${packages[@]}"; do
  if [ -n "${installed[$p]:-}" ]; then
    [ $dry_run -eq 1 ] && echo "present  $p"
  else
    [ $dry_run -eq 1 ] && echo "missing  $p"
    missing+=("$p")
  fi
done
names=$(printf '%s\n' "${chosen[@]}" | awk '!seen[$0]++' | paste -sd' ')
if [ $dry_run -eq 1 ]; then
  echo "install_deps --dry-run ($names): would install ${#missing[@]} of ${#packages[@]} packages${missing[*]:+: ${missing[*]}}"
  exit 0
fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps ($names): all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps ($names): installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
