# blendem: `make run` and `make test` install what is missing (apt, from
# packages.txt), build in Release and run the default case or the test suite.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PACKAGES := $(shell sed -e 's/\#.*//' packages.txt | tr -s ' \n' ' ')
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build run test bench asan tsan fuzz clean

all: build

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

run: build
	$(BUILD)/blendem run cases/default.toml --out out/default --force
	$(BUILD)/blendem report out/default
	@echo "make run: the report of the default case is out/default/report.html"

test: build
	# One test at a time: each uses every core through OpenMP, and oversubscribed
	# OpenMP threads spin against each other.
	cd $(BUILD) && ctest --output-on-failure

bench: build
	$(BUILD)/blendem bench --particles 100000 --steps 200

# The test suite under AddressSanitizer and UndefinedBehaviorSanitizer (debug
# symbols, optimised, without the benchmarks).
asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBLENDEM_BENCH=OFF \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/lsan.supp ctest --output-on-failure

# The threaded tests under ThreadSanitizer. clang with LLVM's OpenMP runtime,
# whose Archer tool tells TSan about OpenMP's barriers (libgomp's are invisible
# to it and would be reported as races).
TSAN_TESTS := Determinism|HalfList|VerletList|ListBuild|Energy|Drum|Restart|CheckpointResume|WallCull|SurfaceField|Momentum|RotatingPaddle
tsan: deps
	cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBLENDEM_BENCH=OFF -DBLENDEM_TEST_THREADS=2 \
	  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS="-fsanitize=thread"
	cmake --build build-tsan -j $(JOBS)
	cd build-tsan && OMP_TOOL_LIBRARIES=$$(ls /usr/lib/llvm-14/lib/libarcher.so) TSAN_OPTIONS="halt_on_error=1 ignore_noninstrumented_modules=1 suppressions=$(CURDIR)/tsan.supp" \
	  ctest --output-on-failure -R "$(TSAN_TESTS)"

# libFuzzer on the case parser, the checkpoint/snapshot readers and the STL
# reader, all three at once for FUZZ_SECONDS (default 30 min); the corpora in
# fuzz/corpus/ grow, and a crash is written to build-fuzz/ as crash-*.
FUZZ_SECONDS ?= 1800
FUZZERS := case_parser checkpoint mesh_reader sdf_file
fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBLENDEM_BENCH=OFF -DBLENDEM_TESTS=OFF \
	  -DBLENDEM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined"
	cmake --build build-fuzz -j $(JOBS) --target $(addsuffix _fuzzer,$(FUZZERS))
	for f in $(FUZZERS); do \
	  (cd build-fuzz && fuzz/$${f}_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=65536 \
	    ../fuzz/corpus/$$f > $$f.log 2>&1; echo "$$f exit $$?" >> $$f.log) & \
	done; wait; for f in $(FUZZERS); do tail -n 2 build-fuzz/$$f.log; done

clean:
	rm -rf $(BUILD) build-asan build-tsan build-fuzz
