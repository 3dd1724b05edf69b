# Quick start: `make demo` and `make test` on a fresh Debian 12 machine.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo
# ccache (when installed) shares objects between build directories and checkouts.
export CCACHE_BASEDIR ?= $(CURDIR)
export CCACHE_NOHASHDIR ?= 1

.PHONY: all deps configure build demo test bench eval eval-gestures eval-synth eval-pose eval-thermal clean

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

# The five default gestures on the sign-digit photos: paper protocol and leave-one-out.
eval-gestures: build
	$(BUILD)/bench/eval_gestures --synth

# The foundation's detector and tracker on synthetic scenes with exact ground truth.
eval-synth: build
	$(BUILD)/bench/eval_synth

# Hand pose against synthetic ground truth (1000 frames: smooth, fast, flip and leave
# sequences with the ArUco marker beside the hand), and anchor jitter on a still hand.
POSE_EVAL = $(BUILD)/eval-pose
eval-pose: build
	@for seq in smooth fast flip leave; do \
	  $(BUILD)/handar synth --out $(POSE_EVAL)/$$seq --frames 250 --seed 11 --sequence $$seq --marker || exit 1; \
	done
	$(BUILD)/handar synth --out $(POSE_EVAL)/static --frames 150 --seed 11 --sequence static
	$(BUILD)/handar eval-pose --out $(POSE_EVAL)/result \
	  --scenes $(POSE_EVAL)/smooth $(POSE_EVAL)/fast $(POSE_EVAL)/flip $(POSE_EVAL)/leave
	$(BUILD)/handar eval-pose --static --out $(POSE_EVAL)/static-result --scenes $(POSE_EVAL)/static

# Thermal touch: Kurz's Table 1 protocol on simulated sequences, ours vs the 4.2 baseline.
eval-thermal: build
	$(BUILD)/bench/eval_thermal

clean:
	rm -rf $(BUILD)
