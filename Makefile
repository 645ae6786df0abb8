# Situate: the two commands are `make run` and `make test`; the rest are their parts.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE   ?= cmake
PORT    ?= 8080
# `make run`: a move of the simulated robot takes the domain's travel time x this (0: at once).
SIM_TIME_SCALE ?= 1

.PHONY: all deps configure build run infer test test-unit bench clean fuzz sanitize test-asan test-tsan lint lint-all api-types api-types-check

all: build

deps:
	@bash deploy/install-deps.sh

$(BUILD)/build.ninja:
	$(CMAKE) -S . -B $(BUILD) -G Ninja

configure: deps $(BUILD)/build.ninja

build: configure web
	$(CMAKE) --build $(BUILD) -j $(JOBS)

# The dashboard and the kiosk (web/): npm ci when node_modules is missing or older than the
# lock file, then the Vite build into web/dist, which situate-server serves.
.PHONY: web
WEB_SOURCES := $(shell find web/src web/public web/index.html web/kiosk.html web/vite.config.ts web/tsconfig.json -type f 2>/dev/null)
web/node_modules/.package-lock.json: web/package-lock.json web/package.json
	cd web && npm ci --no-audit --no-fund
	@touch $@
web/dist/index.html: web/node_modules/.package-lock.json $(WEB_SOURCES)
	cd web && npm run build
	@touch $@
web: deps web/dist/index.html

# Starts situate-server with the simulated Golem-III on the paper's supermarket, moving at the
# domain's travel times (SIM_TIME_SCALE). Development tokens are generated once into
# .cache/dev-tokens and printed; Ctrl-C stops cleanly.
run: build
	@mkdir -p .cache
	@test -s .cache/dev-tokens || printf 'SITUATE_OPERATOR_TOKEN=%s\nSITUATE_KIOSK_TOKEN=%s\n' \
	  "op-$$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')" "kiosk-$$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')" > .cache/dev-tokens
	@set -a; . ./.cache/dev-tokens; set +a; \
	  echo "dashboard:      http://127.0.0.1:$(PORT)/"; \
	  echo "operator token: $$SITUATE_OPERATOR_TOKEN"; \
	  echo "kiosk token:    $$SITUATE_KIOSK_TOKEN"; \
	  exec $(BUILD)/bin/situate-server --config deploy/situate.example.json --port $(PORT) --db .cache/situate.db \
	    --sim-time-scale $(SIM_TIME_SCALE)

# One inference cycle offline on the paper's moment of failure, the three trees printed.
infer: build
	$(BUILD)/bin/situate-infer --domain inference/domains/supermarket/domain.json \
	  --state inference/domains/supermarket/paper-state.json

# The OpenAPI contract test's validators (tests/contract): npm ci when node_modules is missing
# or older than the lock file.
.PHONY: contract-deps
tests/contract/node_modules/.package-lock.json: tests/contract/package-lock.json tests/contract/package.json
	cd tests/contract && npm ci --no-audit --no-fund
	@touch $@
contract-deps: deps tests/contract/node_modules/.package-lock.json

test-unit: build contract-deps
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test: test-unit lint fuzz sanitize

# ---- The style, run (docs/architecture.md, "Everyday habits"). `make lint`: clang-format in check mode on every C++ file;
# clang-tidy (.clang-tidy) on the C++ files changed since LINT_BASE (default: the commit in
# .lint-base, where `make lint-all` last found the whole tree clean; on every file where there is
# no history to compare with, and an error when a full clone lacks the commit); Biome on web/; and
# the dashboard's API types (web/src/api_types.ts) against server/openapi.json. Fails on a
# finding, and when clang-tidy is missing, crashes or leaves a file unchecked.
# `make api-types` regenerates the types after a change to the document.
LINT_BASE ?= $(shell cat .lint-base 2>/dev/null)
# The commit messages after this one follow docs/architecture.md's shape (tests/lint/commit_messages.sh).
COMMIT_BASE ?= 710eb8a
# The C++ files: git's list in a checkout; in an exported tree (git archive, no .git) the
# source folders' files.
LINT_CXX := $(shell git ls-files '*.cpp' '*.hpp' 2>/dev/null || find inference logging offline robot schemas server storage tests -path '*/node_modules' -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print | sort)
API_TYPES := web/src/api_types.ts
lint: build contract-deps
	@echo "lint: clang-format on $(words $(LINT_CXX)) files"
	@clang-format --dry-run --Werror $(LINT_CXX)
	tests/lint/clang_tidy_changed.sh $(BUILD) "$(LINT_BASE)"
	tests/lint/commit_messages.sh $(COMMIT_BASE)
	cd web && npm run --silent lint
	@$(MAKE) --no-print-directory api-types-check

lint-all: build
	tests/lint/clang_tidy_changed.sh $(BUILD) --all

api-types: contract-deps
	cd tests/contract && node_modules/.bin/openapi-typescript ../../server/openapi.json -o ../../$(API_TYPES)

api-types-check: contract-deps
	@tmp=$$(mktemp --suffix=.ts); \
	  (cd tests/contract && node_modules/.bin/openapi-typescript ../../server/openapi.json -o $$tmp >/dev/null) && \
	  if cmp -s $$tmp $(API_TYPES); then rm -f $$tmp; echo "lint: $(API_TYPES) matches server/openapi.json"; \
	  else diff -u $(API_TYPES) $$tmp | head -40; rm -f $$tmp; \
	    echo "lint: $(API_TYPES) differs from server/openapi.json: run make api-types"; exit 1; fi

bench: build
	$(BUILD)/bin/situate-bench-inference --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD) web/dist

# ---- Bad input and sanitizers (RELIABILITY.md). Each has its own build dir.
# `make fuzz`: the libFuzzer targets of tests/fuzz (clang, ASan+UBSan), each run for
# FUZZ_SECONDS on its seed corpus; fails on any crash. `make fuzz FUZZ_SECONDS=600` runs longer.
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 20
ASAN_BUILD   ?= build-asan
TSAN_BUILD   ?= build-tsan
# -Werror stays the normal build's job: sanitizer instrumentation changes what GCC's
# flow-sensitive warnings see, so these builds only report them.
SAN_CMAKE = $(CMAKE) -S . -G Ninja -DSITUATE_WERROR=OFF -DSITUATE_BENCHMARKS=OFF
ASAN_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
TSAN_FLAGS = -fsanitize=thread -fno-omit-frame-pointer
SAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/faults/sanitizer/lsan.supp \
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(CURDIR)/tests/faults/sanitizer/tsan.supp

fuzz: deps
	$(CMAKE) -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
	  -DSITUATE_FUZZ=ON -DSITUATE_BENCHMARKS=OFF
	$(CMAKE) --build $(FUZZ_BUILD) -j $(JOBS) --target situate_fuzz
	tests/fuzz/run_fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# Every ctest suite (gtest binaries and the end-to-end scripts) built with ASan and UBSan.
test-asan: deps
	$(SAN_CMAKE) -B $(ASAN_BUILD) "-DCMAKE_CXX_FLAGS=$(ASAN_FLAGS)" "-DCMAKE_C_FLAGS=$(ASAN_FLAGS)"
	$(CMAKE) --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -j $(JOBS) -LE faults

# The threaded parts under ThreadSanitizer: the server, storage and DDS test binaries, and the
# API, slow-client, security and emergency-stop scripts against a TSan-built situate-server
# (and situate-sim).
TSAN_BINARIES = situate_server_tests situate_storage_tests situate_dds_tests
test-tsan: deps
	$(SAN_CMAKE) -B $(TSAN_BUILD) "-DCMAKE_CXX_FLAGS=$(TSAN_FLAGS)" "-DCMAKE_C_FLAGS=$(TSAN_FLAGS)"
	$(CMAKE) --build $(TSAN_BUILD) -j $(JOBS) --target $(TSAN_BINARIES) situate-server situate-sim
	cd $(TSAN_BUILD) && $(SAN_ENV) ctest --output-on-failure -R '^situate_server_(api|slow_client|security)$$|^situate_estop$$' \
	  $(foreach b,$(TSAN_BINARIES),&& $(SAN_ENV) CYCLONEDDS_URI=file://$(CURDIR)/deploy/cyclonedds-loopback.xml bin/$(b) --gtest_brief=1)

# What `make test` runs of the sanitizers: SANITIZE, empty because both builds together would
# add about an hour to CI's 2 cores; `make test SANITIZE="test-asan test-tsan"` runs them, and
# their last clean runs are recorded in RELIABILITY.md.
SANITIZE ?=
sanitize: $(SANITIZE)
