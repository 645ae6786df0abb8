#!/usr/bin/env bash
# Fails if anything under the inference core reaches outside itself (docs/architecture.md): an
# I/O, network, storage or vision library; files, streams to a terminal, the environment, the
# operating system's headers; threads and their locks; a clock of the wall or a random device.
# The core takes all of these through its ports. Before it checks the core, the check plants
# each forbidden line in a copy of a clean file and must catch every one (a denylist that
# cannot fail checks nothing).
#
#   tests/purity_test.sh INFERENCE_DIR
set -u
dir="${1:?usage: purity_test.sh INFERENCE_DIR}"

# Headers: libraries, files and streams, the operating system, threads and their locks.
headers='boost/|dds/|ddsc/|sqlite3|opencv|SQLiteCpp|nlohmann/|asio|spdlog/|curl/|fmt/'
headers+='|filesystem>|fstream>|iostream>|cstdio>|stdio\.h>|print>'
headers+='|thread>|mutex>|shared_mutex>|condition_variable>|future>|semaphore>|latch>|barrier>|stop_token>'
headers+='|csignal>|signal\.h>|ctime>|time\.h>'
headers+='|unistd\.h>|fcntl\.h>|pthread\.h>|dlfcn\.h>|netdb\.h>|sys/|netinet/|arpa/'
include_re="#[[:space:]]*include[[:space:]]*[<\"]($headers)"
# Names, outside comments, in case a standard header brings them in by another way (<cstdlib>
# itself is allowed for std::abs; its getenv and system are not).
names_re='\b(getenv|secure_getenv|setenv|putenv|fopen|freopen|std::(thread|jthread|async|mutex|filesystem|cout|cerr|clog|random_device)|random_device|system_clock|high_resolution_clock)\b|\b(system|popen)[[:space:]]*\('

# Prints every forbidden line of the C++ files under the folders given (file:line:text), in one
# pass (the machine may be loaded: one process, not one per file).
scan() {
  find "$@" -name '*.[ch]pp' -print0 | xargs -0 -r perl -ne '
    BEGIN { ($inc, $names) = (shift @ARGV, shift @ARGV) }
    (my $code = $_) =~ s{//.*}{};
    print "$ARGV:$.:$_" if /$inc/ || $code =~ /$names/;
  } continue { close ARGV if eof' "$include_re" "$names_re"
}

# The control: each planted line is found, in its own copy of a clean file that is not.
plants=('#include <filesystem>' '#include <mutex>' '#include <future>' '#include <thread>'
  '#include <condition_variable>' '#include <unistd.h>' '#include <sys/stat.h>' '#include <fstream>'
  '#include <ctime>' '#include "boost/asio.hpp"' '#include <sqlite3.h>'
  'const char* home = std::getenv("HOME");' 'const char* home = getenv("HOME");'
  'std::thread worker([] {});' 'auto f = std::async([] { return 1; });'
  'std::random_device seed;' 'auto now = std::chrono::system_clock::now();'
  'int rc = std::system("ls");' 'std::cerr << "x";')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/clean" "$tmp/planted"
printf '// getenv and std::thread in a comment are words, not calls.\n#include <vector>\nint f();\n' >"$tmp/clean/clean.cpp"
for i in "${!plants[@]}"; do
  { cat "$tmp/clean/clean.cpp"; echo "${plants[$i]}"; } >"$tmp/planted/p$i.cpp"
done
found=$(scan "$tmp/clean" "$tmp/planted")
missed=0
if grep -q "/clean/" <<<"$found"; then
  echo "purity check: its control failed: a clean file is called impure:"
  grep "/clean/" <<<"$found"
  missed=1
fi
for i in "${!plants[@]}"; do
  if ! grep -q "/planted/p$i.cpp:4:" <<<"$found"; then
    echo "purity check: its control failed: the planted line '${plants[$i]}' was not caught"
    missed=$((missed + 1))
  fi
done
[ "$missed" -eq 0 ] || exit 1

bad=$(scan "$dir")
if [ -n "$bad" ]; then
  echo "inference/ must stay pure (no I/O, files, environment, OS headers, threads or wall clock); found:"
  echo "$bad"
  exit 1
fi
echo "inference/ is pure: $(find "$dir" -name '*.[ch]pp' | wc -l) files checked (${#plants[@]} planted lines caught)"
