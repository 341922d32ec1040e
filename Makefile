# orchard_nav: set-up, build, test, demo and benchmarks.
# Every recipe runs with Debian's /usr/bin first on PATH (a pyenv python3
# earlier on PATH cannot import rospy).
SHELL := /bin/bash
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)

.PHONY: all deps build test test-long lint demo bench bench-campaigns fuzz soak clean

# make soak SOAK_S=1800: the soak's length in s (wall)
SOAK_S ?= 3600

all: build

deps:
	tools/install-deps.sh

build: deps
	tools/build.sh

test: build
	tools/run-tests.sh

lint: deps
	tools/lint.sh

# End-to-end runs too long or not yet steady enough for make test
# (tests/long/*.test); the verdict as in make test.
test-long: build
	tools/run-long-tests.sh

demo: build
	tools/demo.sh

bench: build
	tools/bench.sh

# The seeded robustness and obstacle campaigns (hours on 2 cores); see the
# header of tools/bench-campaigns.sh for CAMPAIGN_SEEDS and the others.
bench-campaigns: build
	tools/bench-campaigns.sh

soak: build
	source tools/env.sh && tests/soak/run_soak $(SOAK_S)

# Every fuzz target (decoder, emulator, assembler), one after the other,
# FUZZ_S seconds each.
FUZZ_S ?= 60
fuzz: deps
	src/sick_lms_driver/fuzz/run.sh $(FUZZ_S) all

clean:
	rm -rf build devel install logs
