# Quick start: `make demo` and `make test` on a fresh Debian 12 machine.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo

.PHONY: all deps configure build demo test bench eval eval-thermal clean

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Until the live app lands the demo is hand detection on a bundled photo.
demo: build
	$(BUILD)/handar detect --json assets/demo/hand.jpg

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/handar bench

# Accuracy on real photos: finger counts and skin chrominance of the sign-digit set.
eval: build
	$(BUILD)/bench/eval_sign_digits

# Thermal touch: Kurz's Table 1 protocol on simulated sequences, ours vs the 4.2 baseline.
eval-thermal: build
	$(BUILD)/bench/eval_thermal

clean:
	rm -rf $(BUILD)
