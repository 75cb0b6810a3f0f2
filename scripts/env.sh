# Source this file to use the workspace from a shell: the venv with the ROS 2 Jazzy
# wheels, the colcon install space, and loopback-only discovery.
#   source scripts/env.sh
_swqa_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export VIRTUAL_ENV="$_swqa_root/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
# The wheels live in the venv prefix: ament needs it on AMENT_PREFIX_PATH, before and
# after install/setup.bash (which replaces the variable with the install prefixes).
export AMENT_PREFIX_PATH="$VIRTUAL_ENV"
if [ -f "$_swqa_root/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_swqa_root/install/setup.bash"
  export AMENT_PREFIX_PATH="$AMENT_PREFIX_PATH:$VIRTUAL_ENV"
fi
# The command-line tools by name (swqa-run, swqa-reproduce, swqa-bag, ...): the install
# space's lib/<pkg> folders of the packages with tools, where `ros2 run <pkg> <exe>` finds
# them on a full ROS install.
for _swqa_pkg in swqa_bringup swqa_core swqa_bag; do
  export PATH="$_swqa_root/install/$_swqa_pkg/lib/$_swqa_pkg:$PATH"
done
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
# Short reliability timers of Fast DDS (config/fastdds.xml explains why).
export FASTRTPS_DEFAULT_PROFILES_FILE="$_swqa_root/config/fastdds.xml"
unset _swqa_root _swqa_pkg
