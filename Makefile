# The README's two commands: `make demo` (set up, then the main job) and `make test`.
VENV ?= .venv
PY := $(VENV)/bin/python

.PHONY: setup demo test lint format bench

setup:
	bash scripts/setup.sh

demo: setup
	$(PY) examples/scripted_swingup.py

lint:
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

format:
	$(PY) -m ruff format .
	$(PY) -m ruff check --fix .

test: setup lint
	$(PY) -m pytest -n 2 --dist loadfile -q

bench: setup
	$(PY) benchmarks/env_throughput.py
