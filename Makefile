# The README's two commands. Both install what is missing (Debian packages, then pip), then build.
SHELL := /bin/bash
PYTHON ?= python3
APT_PACKAGES := libeigen3-dev libhdf5-dev libgtest-dev cmake g++ make
BUILD_DIR := build/cpp

.PHONY: demo test deps install cpp-test py-test lint bench clean

deps:
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

install: deps
	$(PYTHON) -m pip install -q --upgrade pip >/dev/null 2>&1 || true
	$(PYTHON) -m pip install -q ".[test]"

demo: install
	$(PYTHON) -m gbmpp.demo

cpp-test: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Developer >/dev/null || \
	  cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Developer >/dev/null
	cmake --build $(BUILD_DIR) -j2
	cd $(BUILD_DIR) && ctest --output-on-failure -j2

lint:
	$(PYTHON) -m ruff check python tests bench

py-test: install
	$(PYTHON) -m pytest -q

test: install cpp-test lint py-test

bench: install
	$(PYTHON) bench/bench_step.py

clean:
	rm -rf build
