# Talus top-level entry points. See README.md.
#   make deps   install the Debian packages the build, the tests and the figures need
#   make build  configure and build the release tree (build/bin/talus)
#   make test   deps + build + the whole test suite (release, then the unit tests under ASan+UBSan)
#   make demo   deps + build + run examples/demo.toml into out/demo and draw its figures
#   make bench  run the built-in performance scenarios
#   make fuzz   build the libFuzzer targets (clang, ASan+UBSan) and run each for FUZZ_SECONDS (default 60)
#   make update-golden  rewrite the golden regression data (tests/golden/data) from the release build

SHELL := /bin/bash
JOBS ?= $(shell nproc)
PYTHON ?= /usr/bin/python3
TALUS := build/bin/talus

# One Debian package per line of need; `make deps` installs only those that are missing.
DEB_PACKAGES := g++ cmake ninja-build make git pkg-config \
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev \
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libfmt-dev zlib1g-dev \
  libgtest-dev libgmock-dev googletest libbenchmark-dev libomp-dev \
  libopenmpi-dev openmpi-bin clang libclang-rt-dev clang-format \
  python3 python3-numpy python3-matplotlib python3-pil python3-pandas python3-pytest chromium \
  pybind11-dev python3-dev python3-nbconvert python3-ipykernel

.PHONY: deps build build-asan build-fuzz test test-release test-asan demo bench fuzz format format-check clean \
  update-golden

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

# Each target replays its saved crash inputs (tests/fuzz/regressions/TARGET/), then fuzzes a copy of its
# seed corpus in build-fuzz/corpus/TARGET/ (kept between runs; the source corpus is never written).
# A crash, a sanitizer report or a broken invariant fails the target (the others still run), its input
# saved in build-fuzz/artifacts/TARGET/.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := fuzz_case_config fuzz_fea_spec fuzz_polygon

build-fuzz:
	@[ -f build-fuzz/build.ninja ] || cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz -j $(JOBS)

fuzz: deps build-fuzz
	@fail=0; passed=0; for t in $(FUZZ_TARGETS); do \
	  log=build-fuzz/artifacts/$$t; mkdir -p build-fuzz/corpus/$$t $$log; \
	  cp tests/fuzz/corpus/$$t/* build-fuzz/corpus/$$t/ || exit 1; \
	  if ls tests/fuzz/regressions/$$t/* >/dev/null 2>&1 && \
	     ! build-fuzz/bin/$$t tests/fuzz/regressions/$$t/* >$$log/regressions.log 2>&1; then \
	    tail -40 $$log/regressions.log; echo "make fuzz: $$t fails a saved input of tests/fuzz/regressions/$$t"; \
	    fail=$$((fail + 1)); continue; \
	  fi; \
	  dict=; case $$t in fuzz_case_config|fuzz_fea_spec) dict=-dict=tests/fuzz/toml.dict;; esac; \
	  echo "make fuzz: $$t for $(FUZZ_SECONDS) s"; \
	  if ! build-fuzz/bin/$$t -max_total_time=$(FUZZ_SECONDS) -timeout=30 -print_final_stats=1 $$dict \
	       -artifact_prefix=$$log/ build-fuzz/corpus/$$t >$$log/fuzz.log 2>&1; then \
	    tail -60 $$log/fuzz.log; echo "make fuzz: $$t found a crash (its input is in $$log/)"; fail=$$((fail + 1)); continue; \
	  fi; \
	  echo "make fuzz: $$t: $$(grep -E '^#[0-9]+[[:space:]]+DONE' $$log/fuzz.log | tail -1)"; passed=$$((passed + 1)); \
	done; echo "fuzz: $$passed passed, $$fail failed"; [ $$fail = 0 ]

# Never part of `make test`: the data are rewritten only when asked, and the diff is reviewed before it is
# committed (docs/validation.md, "Golden regression cases").
update-golden: build
	TALUS_UPDATE_GOLDEN=1 build/bin/test_golden

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check:
	@bad=$$(git ls-files '*.cpp' '*.hpp' | xargs -r clang-format --dry-run 2>&1 | grep -c 'warning:' || true); \
	if [ "$$bad" != "0" ]; then git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run 2>&1 | head -20; \
	  echo "format-check: $$bad formatting differences (run 'make format')"; exit 1; fi

clean:
	rm -rf build build-dev build-asan build-fuzz
