# pebsim: the two commands of the README's Quick start, and a few more.
#   make run    install missing Debian packages, build (Release), run the coupled default case
#   make test   the same set-up, then the whole test suite (ctest)
#   make bench  the benchmarks (not part of the tests)
BUILD    ?= build
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CASE     ?= cases/coupled-default.toml
OUTPUT   ?= results/coupled-default
CMAKE_ARGS ?=
PACKAGES := cmake make g++ pkg-config libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev \
            libeigen3-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev python3-numpy \
            python3-matplotlib clang-format zlib1g-dev

.PHONY: all deps configure build run test bench format clean

all: build

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	  else \
	    echo "Missing Debian packages. Install them with:"; \
	    echo "  sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi

configure: deps
	@[ -f $(BUILD)/CMakeCache.txt ] || cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

run: build
	./$(BUILD)/pebsim run $(CASE) --output $(OUTPUT)
	@echo "Results of $(CASE) are in $(OUTPUT)/ (summary.json, pebbles.csv, pebbles.pvd for ParaView, figures/)"

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b; done

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD)
