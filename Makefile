# blendem: `make run` and `make test` install what is missing (apt, from
# packages.txt), build in Release and run the default case or the test suite.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PACKAGES := $(shell sed -e 's/\#.*//' packages.txt | tr -s ' \n' ' ')
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build run test bench asan clean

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
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure

clean:
	rm -rf $(BUILD) build-asan
