# Situate: the two commands are `make run` and `make test`; the rest are their parts.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE   ?= cmake
PORT    ?= 8080

.PHONY: all deps configure build run infer test test-unit bench clean

all: build

deps:
	@bash deploy/install-deps.sh

$(BUILD)/build.ninja:
	$(CMAKE) -S . -B $(BUILD) -G Ninja

configure: deps $(BUILD)/build.ninja

build: configure
	$(CMAKE) --build $(BUILD) -j $(JOBS)

# Starts situate-server with the simulated Golem-III on the paper's supermarket. Development
# tokens are generated once into .cache/dev-tokens and printed; Ctrl-C stops cleanly.
run: build
	@mkdir -p .cache
	@test -s .cache/dev-tokens || printf 'SITUATE_OPERATOR_TOKEN=%s\nSITUATE_KIOSK_TOKEN=%s\n' \
	  "op-$$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')" "kiosk-$$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')" > .cache/dev-tokens
	@set -a; . ./.cache/dev-tokens; set +a; \
	  echo "dashboard:      http://127.0.0.1:$(PORT)/"; \
	  echo "operator token: $$SITUATE_OPERATOR_TOKEN"; \
	  echo "kiosk token:    $$SITUATE_KIOSK_TOKEN"; \
	  exec $(BUILD)/bin/situate-server --config deploy/situate.example.json --port $(PORT) --db .cache/situate.db

# One inference cycle offline on the paper's moment of failure, the three trees printed.
infer: build
	$(BUILD)/bin/situate-infer --domain inference/domains/supermarket/domain.json \
	  --state inference/domains/supermarket/paper-state.json

test-unit: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test: test-unit

bench: build
	$(BUILD)/bin/situate-bench-inference --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD)
