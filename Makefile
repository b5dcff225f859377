# The README's two commands: `make demo` and `make test`. Both set up .venv from scratch.
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# torch first and pinned: 2.13.0 is a CPU wheel; an open range pulls a multi-GB CUDA build.
TORCH  := torch==2.13.0

.PHONY: demo test test-slow java clean

demo: $(STAMP) java
	$(VENV)/bin/kb-agent demo

# two pytest-xdist workers: the parallelism the suite was checked at, busy cores included
test: $(STAMP) java
	$(PY) -m pytest -q -n 2

test-slow: $(STAMP) java
	$(PY) -m pytest -q -n 2 -m slow

$(STAMP): pyproject.toml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q $(TORCH)
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

java:
	@sh scripts/check-java.sh

clean:
	rm -rf $(VENV) .pytest_cache
