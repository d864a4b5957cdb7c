# The README's two commands. Both install what is missing (Debian packages, then a project
# virtual environment in .venv with pip), then build. Debian's and Ubuntu's own Python refuse
# `pip install` outside a virtual environment (PEP 668), so everything goes into .venv.
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
APT_PACKAGES := libeigen3-dev libhdf5-dev libgtest-dev cmake g++ make clang-format
# make test only: the report.html test opens the page in headless Chromium (Debian's package;
# Ubuntu ships Chromium as a snap, and there that one test is skipped with its reason)
TEST_APT_PACKAGES := chromium-headless-shell
BUILD_DIR := build/cpp
CPP_SOURCES = $(shell find cpp tests/cpp -name '*.cpp' -o -name '*.hpp')

.PHONY: demo test deps test-deps venv install install-test cpp-test lint py-test bench clean

deps:
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	python3 -c 'import ensurepip' >/dev/null 2>&1 || missing="$$missing python3-venv"; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

test-deps: deps
	@for p in $(TEST_APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 && continue; \
	  apt-cache show $$p >/dev/null 2>&1 || apt-get update -qq; \
	  if apt-cache show $$p >/dev/null 2>&1; then \
	    echo "installing Debian package: $$p"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$p || \
	      echo "note: $$p did not install: the report.html browser test is skipped"; \
	  else echo "note: no Debian package $$p here: the report.html browser test is skipped"; fi; \
	done

$(PY): | deps
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

venv: $(PY)

# the demo needs only the package; the tests add pytest, ruff, import-linter, mypy, hypothesis, dask
install: deps venv
	$(PY) -m pip install -q .

install-test: deps test-deps venv
	$(PY) -m pip install -q ".[test]"

demo: install
	$(VENV)/bin/gbmpp demo --force

cpp-test: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Developer >/dev/null 2>&1 || \
	  cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Developer >/dev/null
	cmake --build $(BUILD_DIR) -j2
	cd $(BUILD_DIR) && ctest --output-on-failure -j2

lint: install-test
	$(PY) -m ruff check python tests bench
	$(PY) -m ruff format --check python tests bench
	$(VENV)/bin/lint-imports
	$(PY) -m mypy
	clang-format --dry-run --Werror $(CPP_SOURCES)

py-test: install-test
	$(PY) -m pytest -q

test: install-test cpp-test lint py-test

bench: install
	$(PY) bench/bench_step.py

clean:
	rm -rf build
