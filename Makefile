# swqa_sil: every target sets up what it needs (a venv with the ROS 2 Jazzy wheels,
# then a colcon build of src/) and runs through scripts/env.sh.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.requirements.stamp
ENV := source scripts/env.sh &&
PYTEST_ARGS ?=
# make test runs the test files in this many pytest-xdist workers, a file's tests in one
# worker in order (0: all in this process, as plain pytest does).
TEST_WORKERS ?= 2

.PHONY: setup build demo test reproduce docs figures golden bench clean tuning baselines-campaigns

setup: $(STAMP) build

$(STAMP): requirements.txt requirements-test.txt
	@test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --disable-pip-version-check \
	    -r requirements.txt -r requirements-test.txt
	@touch $(STAMP)

build: $(STAMP)
	@mkdir -p log; $(ENV) colcon build --symlink-install --event-handlers console_cohesion- summary+ \
	    > log/colcon-build.txt 2>&1 || { mkdir -p log; cat log/colcon-build.txt; exit 1; }
	@tail -n 1 log/colcon-build.txt
	@# Compile the kernels into their on-disk cache now (or load them: a second run with
	@# nothing changed takes a second), so that no node or test compiles at start-up.
	@$(ENV) python -m swqa_core.cli.kernels --if-needed

# The main job: the paper's take-off (S2) through the ROS graph, recorded, summarised.
demo: setup
	@$(ENV) swqa-run S2 --bag S2_demo --overwrite

test: setup
	@$(ENV) python -m pytest tests -n $(TEST_WORKERS) --dist loadfile $(PYTEST_ARGS)

reproduce: setup
	@$(ENV) swqa-reproduce --json docs/reproduction.json --update-doc docs/reproduction.md

# Every generated block of docs/ (tables and numbers that tests check for staleness).
docs: reproduce
	@$(ENV) swqa-scenario keys --update-doc docs/scenarios.md
	@$(ENV) python -m swqa_core.analysis.models_report --update-doc docs/models.md \
	    --figures docs/figures > /dev/null
	@$(ENV) python -m swqa_core.campaign.examples --update-doc docs/campaigns.md \
	    --figures docs/figures > /dev/null
	@$(ENV) swqa-compare --update-doc docs/baselines.md --figures docs/figures \
	    --out bags/compare > /dev/null
	@$(ENV) swqa-latency --update-doc docs/latency.md --figures docs/figures > /dev/null
	@$(ENV) python -m swqa_core.reports.outcomes --update-doc docs/outcomes.md > /dev/null
	@$(ENV) python -m swqa_core.reports.back_transition --update-doc docs/back-transition.md \
	    --campaign-dir docs/back-transition/campaigns > /dev/null
	@$(ENV) python -m swqa_core.tuning.examples --update-doc docs/tuning.md \
	    --figures docs/figures > /dev/null

# The shipped tuning example whole (tens of minutes): config/tuning/S2_real.yaml into
# tuning/S2_real, its record into docs/tuning/S2_real, config/scenarios/S2_real_tuned.yaml,
# then the blocks and figures of docs/tuning.md.
tuning: setup
	@$(ENV) swqa-tune S2_real --workers 2 --out tuning/S2_real
	@$(ENV) python -m swqa_core.tuning.examples --from tuning/S2_real \
	    --update-doc docs/tuning.md --figures docs/figures > /dev/null

# The controllers over campaigns (docs/baselines.md, "Over campaigns"): each law x
# scenario as a campaign of 200 paired flights into docs/baselines/campaigns (a campaign
# on disk is not flown again: remove its directory to fly it anew), then the generated
# blocks from the stored tables. Not part of `make docs`: it flies 4000 flights.
baselines-campaigns: setup
	@$(ENV) nice -n 10 swqa-compare --campaign --processes 2 \
	    --campaign-dir docs/baselines/campaigns --update-doc docs/baselines.md > /dev/null

# docs/figures: S1, S2, S3 flown through the graph, then the paper's Fig. 2 and Fig. 3; the
# same of B1, B2, B2_real (docs/figures/back-transition) and of M1 (docs/figures/mission).
# swqa-run's exit is the flight's outcome (6-8 for a flight that did not succeed): only a
# failed run (1) or bad input (2) stops it.
figures: setup
	@$(ENV) for s in S1 S2 S3 B1 B2 B2_real M1; do \
	        swqa-run $$s --bag docs_$$s --overwrite > /dev/null; rc=$$?; \
	        if [ $$rc -eq 1 ] || [ $$rc -eq 2 ]; then echo "swqa-run $$s failed ($$rc)"; exit 1; fi; \
	    done; \
	    swqa-report bags/docs_S1 bags/docs_S2 bags/docs_S3 --out docs/figures && \
	    swqa-report bags/docs_B1 bags/docs_B2 bags/docs_B2_real --out docs/figures/back-transition && \
	    swqa-report bags/docs_M1 --out docs/figures/mission

# The small S2 bag the tests replay (bags/golden/S2).
golden: setup
	@$(ENV) swqa-run S2 --bags-dir bags/golden --bag S2 --overwrite

bench: setup
	@$(ENV) python bench/offline.py && python bench/sil.py && python bench/record.py

clean:
	rm -rf build install log
