# Quick start: `make demo` and `make test` on a fresh Debian 12 machine.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo
# ccache (when installed) shares objects between build directories and checkouts.
export CCACHE_BASEDIR ?= $(CURDIR)
export CCACHE_NOHASHDIR ?= 1

.PHONY: all deps configure build demo demo-strip test bench soak eval eval-gestures eval-synth eval-pose eval-thermal eval-numpad eval-contacts clean
.PHONY: backgrounds eval-hands eval-hands-tune eval-pose-pool eval-pose-pool-tune eval-occlusion eval-occlusion-tune
.PHONY: eval-gestures-pool eval-gestures-pool-tune templates hand-map
.PHONY: test-asan fuzz tidy

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Live with a camera, else the bundled demo input (headless without a display). Builds the
# handar binary only; `make test` (or `make build`) builds the tests, benchmarks and evaluations.
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target handar
	$(BUILD)/handar demo --out $(BUILD)/demo

# The README's picture (docs/demo-strip.png): four frames of the demo's video side by side.
demo-strip: demo
	@cmake --build $(BUILD) -j $(JOBS) --target handar_make_demo_strip
	$(BUILD)/tools/handar_make_demo_strip $(BUILD)/demo/demo.mp4 docs/demo-strip.png 240 12 47 100 150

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

# The background pool (assets/background_pool.tsv): real photos from Debian packages,
# fetched into $(BUILD)/backgrounds/{tune,test}.
backgrounds:
	@scripts/fetch-backgrounds.sh $(CURDIR)/$(BUILD)/backgrounds

# Hand extraction and the marker pose over the pool's test half: 20 seeds never tuned on,
# every sequence kind, the six skin tones in turn (docs/vision.md, "Evaluation").
HANDS_EVAL = $(BUILD)/eval-hands
eval-hands: build backgrounds
	$(BUILD)/handar eval-hands --background $(BUILD)/backgrounds/test --seeds 500-519 \
	  --baseline assets/configs/box-only.json --out $(HANDS_EVAL)/test
	$(BUILD)/handar eval-hands --seeds 500-519 --out $(HANDS_EVAL)/bundled

# The same over the tuning half and the tuning seeds, for choosing settings.
eval-hands-tune: build backgrounds
	$(BUILD)/handar eval-hands --background $(BUILD)/backgrounds/tune --seeds 100-119 \
	  --out $(HANDS_EVAL)/tune

# The marker pose over the pool's test half (150 frames a run: a turn of the flip
# sequence, a leave and return), beside the pose without gate, palm check and hold
# (docs/pose.md, "Evaluation over the pool"); the bundled demo's pose against its truth.
eval-pose-pool: build backgrounds
	$(BUILD)/handar eval-pose --background $(BUILD)/backgrounds/test --seeds 500-519 \
	  --baseline assets/configs/pose-ungated.json --out $(POSE_EVAL)/pool-test
	$(BUILD)/handar eval-pose --scenes assets/demo --out $(POSE_EVAL)/demo

# The same over the tuning half and the tuning seeds, for choosing settings.
eval-pose-pool-tune: build backgrounds
	$(BUILD)/handar eval-pose --background $(BUILD)/backgrounds/tune --seeds 100-119 \
	  --baseline assets/configs/pose-ungated.json --out $(POSE_EVAL)/pool-tune

# Hands hiding the model: the right hand sweeping in front of the left over the pool's test
# half, with the exact masks and pose and with the pipeline's own (docs/occlusion.md).
OCCLUSION_EVAL = $(BUILD)/eval-occlusion
eval-occlusion: build backgrounds
	$(BUILD)/handar eval-occlusion --background $(BUILD)/backgrounds/test --seeds 500-519 \
	  --out $(OCCLUSION_EVAL)/test

# The same over the tuning half and the tuning seeds, for choosing settings.
eval-occlusion-tune: build backgrounds
	$(BUILD)/handar eval-occlusion --background $(BUILD)/backgrounds/tune --seeds 100-111 \
	  --out $(OCCLUSION_EVAL)/tune

# The shipped gesture store against synthetic right hands over the pool's test half, beside
# the store of the sign-digit photos alone, and the latency of gesture changes
# (docs/gestures.md, "Out of the box").
GESTURES_EVAL = $(BUILD)/eval-gestures
eval-gestures-pool: build backgrounds $(BUILD)/templates-sign-digits/index.json
	$(BUILD)/handar eval-gestures --background $(BUILD)/backgrounds/test --seeds 500-519 \
	  --baseline-templates $(BUILD)/templates-sign-digits --out $(GESTURES_EVAL)/test

# The same over the tuning half and the tuning seeds, for choosing the store.
eval-gestures-pool-tune: build backgrounds $(BUILD)/templates-sign-digits/index.json
	$(BUILD)/handar eval-gestures --background $(BUILD)/backgrounds/tune --seeds 100-119 \
	  --baseline-templates $(BUILD)/templates-sign-digits --out $(GESTURES_EVAL)/tune

# The store of the sign-digit photos alone (no synthetic runs): the baseline above.
$(BUILD)/templates-sign-digits/index.json: scripts/make-default-templates.sh | build
	scripts/make-default-templates.sh $(BUILD) 0 $(BUILD)/templates-sign-digits

# Rebuilds the shipped gesture store (templates/) with record-templates.
templates: build
	scripts/make-default-templates.sh $(BUILD)

# Retrains the hand map network (assets/hand_map.onnx) on the pool's tuning half.
hand-map: build backgrounds
	scripts/train-hand-map.sh $(BUILD)

# Thermal touch: Kurz's Table 1 protocol on simulated sequences, ours vs the 4.2 baseline.
eval-thermal: build
	$(BUILD)/bench/eval_thermal

# Thermal touch: the numpad experiment of Kurz 5.2.2 (100 touches on 25 mm keys) in simulation.
eval-numpad: build
	$(BUILD)/bench/eval_numpad

# Contact maps: simulated grasp captures (teapot, four thermal cameras) against their prints.
eval-contacts: build
	$(BUILD)/bench/eval_contacts

# The live pipeline + OSMesa render per 640x480 frame (median) and memory over 100,000
# synthetic frames (RSS at start, peak, end).
soak: build
	$(BUILD)/bench/live_soak --frames 100000

clean:
	rm -rf $(BUILD)

# Hardening (docs/hardening.md). The whole suite under AddressSanitizer and
# UndefinedBehaviorSanitizer in its own build directory; suppressions in .sanitizers/.
# -O1 (not the release -O2) halves the compile time and keeps sanitizer stacks exact;
# only the executables ctest runs are built (no benchmarks, evaluations or tools).
ASAN_BUILD ?= build-asan
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
ASAN_TARGETS = handar handar-bench handar_tests handar_render_tests handar_io_tests handar_synth_tests \
  handar_contacts_tests handar_alloc_tests handar_bad_input_tests handar_bad_input_fixtures \
  handar_fuzz_replay live_soak
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Asan -DCMAKE_CXX_FLAGS_ASAN="-O1 -g -DNDEBUG" \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" >/dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS) --target $(ASAN_TARGETS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS="$$(cat $(CURDIR)/.sanitizers/asan_options)" \
	  LSAN_OPTIONS="suppressions=$(CURDIR)/.sanitizers/lsan.supp:print_suppressions=0" \
	  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
	  ctest --output-on-failure -j $(JOBS)

# libFuzzer (clang) on every fuzz target of tests/fuzz/, FUZZ_SECONDS each, with ASan and
# UBSan; corpora grow in $(FUZZ_BUILD)/fuzz-corpus/, crashing inputs in fuzz-artifacts/.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_FLAGS = -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
# A subset: make fuzz FUZZ_TARGETS="frame_convert hand_model" (names of tests/fuzz/).
FUZZ_TARGETS ?= gltf config template_index camera_yaml hand_model thermal_meta thermal_frame frame_convert \
  widget_layout surface obj_mesh thermal_rig contact_camera
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DHANDAR_LIBFUZZER=ON -DCMAKE_CXX_FLAGS="$(FUZZ_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	scripts/run-fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# clang-tidy over src/ with the checks of .clang-tidy (each with its reason); any finding fails.
# Its own build directory, configured file by file (no unity sources) for the compile commands.
TIDY_BUILD ?= build-tidy
tidy: deps
	@cmake -S . -B $(TIDY_BUILD) $(CMAKE_FLAGS) -DHANDAR_UNITY_BUILD=OFF >/dev/null
	run-clang-tidy -p $(TIDY_BUILD) -j $(JOBS) -quiet '$(CURDIR)/src/.*\.cc$$'
