#!/bin/bash
# Situate under load: the service figures of BENCHMARKS.md's opening table
# (tests/bench/figures.sh calls it). Not a test: it
# asserts nothing about speed, it prints figures.
#
# usage: tests/load/run_load.sh BIN_DIR [what...]     what: state nginx fanout fanout-node
#        (default: state nginx fanout)
#   environment: THREADS (wrk threads, 2), CONNECTIONS (wrk connections, 50), DURATION (10s),
#                IO_THREADS (the server's io_threads, 2), WS_QUEUE (limits.ws_queue, 256),
#                SUBSCRIBERS (500), ROUNDS (5 paper runs for the fan-out)
#
# state:  wrk --latency against GET /api/v1/state with an operator token (situate-server
#         --robot sim on the paper's world, a temporary config and database, a free port).
# nginx:  wrk with the same threads and connections against nginx serving a static file of the
#         same size as the state response, on a free loopback port (non-daemon, config in a
#         temporary directory, worker_processes = IO_THREADS, stopped after).
# fanout: BIN_DIR/situate-bench-fanout (tests/load/fanout_client.cpp, Beast clients on one
#         thread): SUBSCRIBERS WebSocket clients, ROUNDS paper runs; then the server's own
#         delivery histogram from /metrics.
# fanout-node: the same with tests/load/ws_fanout.mjs (node's ws: a costlier receiver).
# Needs wrk and nginx (deploy/packages.txt), node and tests/contract's node_modules (npm ci).
set -euo pipefail
BIN=$(cd "${1:?usage: run_load.sh BIN_DIR [state nginx fanout]}" && pwd)
shift
WHAT=${*:-state nginx fanout}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
THREADS=${THREADS:-2}
CONNECTIONS=${CONNECTIONS:-50}
DURATION=${DURATION:-10s}
IO_THREADS=${IO_THREADS:-2}
WS_QUEUE=${WS_QUEUE:-256}
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$SRC/deploy/cyclonedds-loopback.xml}
OPERATOR=load-operator-$RANDOM$RANDOM
KIOSK=load-kiosk-$RANDOM$RANDOM

TMP=$(mktemp -d /tmp/situate-load.XXXXXX)
chmod 755 "$TMP"  # nginx's workers run as nobody and read the static file here
SERVER_PID=
NGINX_PID=
cleanup() {
  [ -n "$SERVER_PID" ] && kill "$SERVER_PID" 2>/dev/null && wait "$SERVER_PID" 2>/dev/null || true
  [ -n "$NGINX_PID" ] && kill -QUIT "$NGINX_PID" 2>/dev/null && wait "$NGINX_PID" 2>/dev/null || true
  rm -rf "$TMP"
}
trap cleanup EXIT

# The server process's user + system CPU in clock ticks (100 a second on Linux).
server_cpu() { awk '{ print $14 + $15 }' "/proc/$SERVER_PID/stat"; }

free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(uname -r)"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"

cat > "$TMP/situate.json" <<EOF
{
  "listen": { "address": "127.0.0.1", "port": 0 },
  "io_threads": $IO_THREADS,
  "tokens": [
    { "token": "$OPERATOR", "role": "operator", "name": "operator" },
    { "token": "$KIOSK", "role": "kiosk", "name": "kiosk-1" }
  ],
  "limits": { "body_bytes": 65536, "header_bytes": 8192, "request_timeout_ms": 30000, "ws_queue": $WS_QUEUE },
  "robot": "sim",
  "world": "$SRC/robot/sim/worlds/paper.json",
  "domain": "$SRC/inference/domains/supermarket/domain.json",
  "task": "$SRC/inference/domains/supermarket/task.json",
  "web_root": "$SRC/web/dist",
  "step_delay_ms": 0
}
EOF
(cd "$TMP" && exec env -u SITUATE_OPERATOR_TOKEN -u SITUATE_KIOSK_TOKEN \
   "$BIN/situate-server" --config "$TMP/situate.json" --port 0 --db "$TMP/load.db" > "$TMP/server.out" 2> "$TMP/server.err") &
SERVER_PID=$!
for _ in $(seq 100); do grep -q '^listening on' "$TMP/server.out" 2>/dev/null && break; sleep 0.1; done
PORT=$(sed -n 's#^listening on http://127.0.0.1:##p' "$TMP/server.out")
[ -n "$PORT" ] || { cat "$TMP/server.err"; exit 1; }
echo "situate-server on 127.0.0.1:$PORT, io_threads $IO_THREADS, ws_queue $WS_QUEUE"

curl -sf -H "Authorization: Bearer $OPERATOR" "http://127.0.0.1:$PORT/api/v1/state" > "$TMP/state.json"
SIZE=$(stat -c %s "$TMP/state.json")
echo "GET /api/v1/state: $SIZE bytes"

WRK="wrk -t$THREADS -c$CONNECTIONS -d$DURATION --latency"
for w in $WHAT; do
  case $w in
    state)
      echo "== $WRK -H 'Authorization: Bearer <operator>' http://127.0.0.1:$PORT/api/v1/state"
      echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
      $WRK -H "Authorization: Bearer $OPERATOR" "http://127.0.0.1:$PORT/api/v1/state"
      ;;
    nginx)
      mkdir -p "$TMP/www"
      head -c "$SIZE" /dev/zero | tr '\0' 'x' > "$TMP/www/state.json"
      NPORT=$(free_port)
      cat > "$TMP/nginx.conf" <<EOF
worker_processes $IO_THREADS;
daemon off;
pid $TMP/nginx.pid;
error_log $TMP/nginx-error.log;
events { worker_connections 1024; }
http {
  access_log off;
  keepalive_requests 1000000;
  client_body_temp_path $TMP/nginx-body;
  proxy_temp_path $TMP/nginx-proxy;
  fastcgi_temp_path $TMP/nginx-fastcgi;
  uwsgi_temp_path $TMP/nginx-uwsgi;
  scgi_temp_path $TMP/nginx-scgi;
  default_type application/json;
  server { listen 127.0.0.1:$NPORT; root $TMP/www; }
}
EOF
      nginx -p "$TMP" -e "$TMP/nginx-error.log" -c "$TMP/nginx.conf" &
      NGINX_PID=$!
      for _ in $(seq 50); do curl -sf -o /dev/null "http://127.0.0.1:$NPORT/state.json" && break; sleep 0.1; done
      echo "== nginx $(nginx -v 2>&1 | sed 's#.*/##'), worker_processes $IO_THREADS, static file of $SIZE bytes"
      echo "== $WRK http://127.0.0.1:$NPORT/state.json"
      echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
      $WRK "http://127.0.0.1:$NPORT/state.json"
      kill -QUIT "$NGINX_PID"; wait "$NGINX_PID" || true
      NGINX_PID=
      ;;
    fanout|fanout-node)
      CPU0=$(server_cpu)
      if [ "$w" = fanout ]; then
        echo "== $BIN/situate-bench-fanout PORT <operator> <kiosk> ${SUBSCRIBERS:-500} ${ROUNDS:-5}"
        echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
        "$BIN/situate-bench-fanout" "$PORT" "$OPERATOR" "$KIOSK" "${SUBSCRIBERS:-500}" "${ROUNDS:-5}"
      else
        echo "== node tests/load/ws_fanout.mjs PORT <operator> <kiosk> ${SUBSCRIBERS:-500} ${ROUNDS:-5}"
        echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
        node "$SRC/tests/load/ws_fanout.mjs" "$PORT" "$OPERATOR" "$KIOSK" "${SUBSCRIBERS:-500}" "${ROUNDS:-5}"
      fi
      CPU1=$(server_cpu)
      echo "situate-server CPU during the run: $(awk -v a="$CPU0" -v b="$CPU1" 'BEGIN { printf "%.2f s", (b - a) / 100 }') (its own threads, not the simulator's)"
      # The server's own part: publication to the frame written, per subscriber (all runs so far).
      echo "server side (situate_websocket_delivery_seconds, cumulative over the runs of this server):"
      curl -sf "http://127.0.0.1:$PORT/metrics" | awk '
        /^situate_websocket_delivery_seconds_bucket/ { match($0, /le="[^"]*"/); le = substr($0, RSTART + 4, RLENGTH - 5); n[++k] = le; c[k] = $NF }
        /^situate_websocket_delivery_seconds_count/ { total = $NF }
        END { if (!total) { print "  no deliveries"; exit }
              for (i = 1; i <= k; i++) printf "  <= %s s: %.1f%%\n", n[i], 100 * c[i] / total
              printf "  deliveries: %d\n", total }'
      ;;
    *) echo "unknown: $w (state nginx fanout fanout-node)"; exit 2 ;;
  esac
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
