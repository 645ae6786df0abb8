#!/bin/sh
# situate-server links no OpenCV (only the simulator recognizes images: robot/vision, linked by
# situate-sim); the check itself is seen to work on situate-sim, which does.
# usage: server_links_test.sh BIN_DIR
set -u
bin="$1"
opencv_of() { ldd "$1" | grep -o 'libopencv_[a-z0-9_]*' | sort -u; }
server=$(opencv_of "$bin/situate-server")
sim=$(opencv_of "$bin/situate-sim")
if [ -n "$server" ]; then
  echo "FAIL: situate-server links OpenCV:" $server
  exit 1
fi
if [ -z "$sim" ]; then
  echo "FAIL: situate-sim links no OpenCV: the check cannot see a link"
  exit 1
fi
echo "ok: situate-server links no OpenCV; situate-sim links" $sim
