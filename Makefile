# Talus top-level entry points. See README.md.
#   make deps   install the Debian packages the build, the tests and the figures need
#   make build  configure and build the release tree (build/bin/talus)
#   make test   deps + build + the whole test suite (release, then the unit tests under ASan+UBSan)
#   make demo   deps + build + run examples/demo.toml into out/demo and draw its figures
#   make bench  run the built-in performance scenarios

SHELL := /bin/bash
JOBS ?= $(shell nproc)
PYTHON ?= /usr/bin/python3
TALUS := build/bin/talus

# One Debian package per line of need; `make deps` installs only those that are missing.
DEB_PACKAGES := g++ cmake ninja-build make git pkg-config \
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev \
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libfmt-dev \
  libgtest-dev libgmock-dev googletest libbenchmark-dev libomp-dev \
  libopenmpi-dev openmpi-bin clang clang-format \
  python3 python3-numpy python3-matplotlib python3-pil

.PHONY: deps build build-asan test test-release test-asan demo bench format format-check clean

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing $$missing"; \
	  SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	fi

build/build.ninja:
	cmake --preset release >/dev/null

build: build/build.ninja
	cmake --build --preset release -j $(JOBS)

build-asan:
	@[ -f build-asan/build.ninja ] || cmake --preset asan >/dev/null
	cmake --build --preset asan -j $(JOBS)

test-release: build
	ctest --preset release -j $(JOBS)

test-asan: build-asan
	ctest --preset asan -j $(JOBS)

test: deps format-check
	$(MAKE) test-release
	$(MAKE) test-asan

demo: deps build
	$(TALUS) run examples/demo.toml --out out/demo --force && $(TALUS) plot out/demo
	@echo "make demo: results in out/demo, figures in out/demo/figures"

bench: deps build
	$(TALUS) bench

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check:
	@bad=$$(git ls-files '*.cpp' '*.hpp' | xargs -r clang-format --dry-run 2>&1 | grep -c 'warning:' || true); \
	if [ "$$bad" != "0" ]; then git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run 2>&1 | head -20; \
	  echo "format-check: $$bad formatting differences (run 'make format')"; exit 1; fi

clean:
	rm -rf build build-dev build-asan
