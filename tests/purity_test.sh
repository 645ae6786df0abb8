#!/usr/bin/env bash
# Fails if anything under the inference core includes an I/O library (docs/architecture.md).
set -u
dir="${1:?usage: purity_test.sh INFERENCE_DIR}"
bad=$(grep -rnE '#[[:space:]]*include[[:space:]]*[<"](boost/|dds/|ddsc/|sqlite3|opencv|SQLiteCpp|nlohmann/|asio|sys/socket|thread>|fstream>|iostream>|cstdio>)' "$dir" || true)
if [ -n "$bad" ]; then
  echo "inference/ must stay pure (no I/O libraries, files or threads); found:"
  echo "$bad"
  exit 1
fi
echo "inference/ is pure: $(find "$dir" -name '*.[ch]pp' | wc -l) files checked"
