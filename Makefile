# Situate: the two commands are `make run` and `make test`; the rest are their parts.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE   ?= cmake
PORT    ?= 8080

.PHONY: all deps configure build run test test-unit bench clean

all: build

deps:
	@bash deploy/install-deps.sh

$(BUILD)/build.ninja:
	$(CMAKE) -S . -B $(BUILD) -G Ninja

configure: deps $(BUILD)/build.ninja

build: configure
	$(CMAKE) --build $(BUILD) -j $(JOBS)

# Until the server lands (issue 5) `make run` runs one daily-life inference cycle offline on
# the paper's moment of failure and prints the three trees.
run: build
	$(BUILD)/bin/situate-infer --domain inference/domains/supermarket/domain.json \
	  --state inference/domains/supermarket/paper-state.json

test-unit: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test: test-unit

bench: build
	$(BUILD)/bin/situate-bench-inference --benchmark_min_time=0.2

clean:
	rm -rf $(BUILD)
