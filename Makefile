# SPDX-License-Identifier: MIT
# Every target bootstraps .venv from pyproject.toml on a fresh machine.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
OCTO   := $(BIN)/octofuzz

# make rtl / make synth on your own spec and configs: make rtl SPEC=my.toml FIXED="a.toml b.toml"
# MEXHAT = frame sizes of the Mexican-hat video core (MEXHAT="640x360 3840x2160"; MEXHAT= none)
SPEC     ?= paper
FIXED    ?= golden/configs/paper-q.toml golden/configs/paper-q-wavg.toml
HOPFIELD ?= hopfield-paper
MEXHAT   ?= 640x360
CORES    := --spec $(SPEC) $(addprefix --fixed ,$(FIXED)) $(addprefix --hopfield ,$(HOPFIELD)) \
            $(addprefix --mexhat ,$(MEXHAT))

.PHONY: all venv test test-fast formal lint rtl synth vectors report report-closed-loop report-vision bench verify-exhaustive verify-matrix cosim-mexhat pynq-venv clean

all: test

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

## make test: make lint, then every test: unit tests, golden-vs-float checks, RTL-vs-golden
## cosimulation (Verilator), Yosys checks, SymbiYosys proofs
test: lint
	$(BIN)/python -m pytest -n 2 --dist loadgroup

## make test-fast: the tests that start no simulator, synthesis or proof tool and are not slow
## (markers in pyproject.toml; tests/conftest.py fails an unmarked test that starts a tool)
test-fast: $(STAMP)
	$(BIN)/python -m pytest -n 2 -m "not sim and not slow"

## make formal: only the SymbiYosys tasks of make test (docs/formal.md)
formal: $(STAMP)
	$(BIN)/python -m pytest tests/test_formal.py tests/test_formal_axil.py tests/test_formal_axis.py -n 2 --dist load

## make lint: ruff check + ruff format --check over LINT_PATHS (the whole tree; both pass)
LINT_PATHS := .
lint: $(STAMP)
	$(BIN)/ruff check $(LINT_PATHS)
	$(BIN)/ruff format --check $(LINT_PATHS)

## make rtl: SystemVerilog + register map + manifest into build/rtl/
rtl: $(STAMP)
	$(OCTO) rtl $(CORES) --out build/rtl

synth: $(STAMP)
	$(OCTO) synth $(CORES)

vectors: $(STAMP)
	$(OCTO) vectors --spec paper --fixed paper-q --out build/vectors
	$(OCTO) vectors --hopfield hopfield-paper --out build/vectors/hopfield-paper

report: $(STAMP)
	$(OCTO) report quant --spec paper --fixed golden/configs/paper-q.toml --fixed golden/configs/paper-q-wavg.toml --out build/reports/quant
	$(OCTO) harvester --plot build/reports/harvester

## make report-closed-loop: every controller x disturbance beside the paper's 1.041 s / 4.036 s (2.5 min here)
report-closed-loop: $(STAMP)
	$(OCTO) report closed-loop --out build/reports/closed-loop

## make report-vision: a 200-image realistic kerb set (seed 1001, held out; tuned on seeds 11, 21 and 22) and the 106-image horizontal set (seed 1), both front-ends' accuracy per condition, the worst cases annotated
report-vision: $(STAMP)
	$(OCTO) dataset curb --realistic --count 200 --seed 1001 --out build/datasets/kerb-real-s1001
	$(OCTO) report vision --data build/datasets/kerb-real-s1001 --failures 12
	$(OCTO) dataset curb --count 106 --seed 1 --out build/datasets/curb-s1
	$(OCTO) report vision --data build/datasets/curb-s1

bench: $(STAMP)
	$(BIN)/python -m bench

## make cosim-mexhat: the Mexican-hat video core on 3 whole generated 1280x720 frames (Verilator, full rate); exit 1 on any mismatch
cosim-mexhat: $(STAMP)
	$(BIN)/python -m octofuzz.vision.mexhat_cosim --size 1280x720 --count 3

## make verify-exhaustive [CLUSTER=local:N|tcp://HOST:PORT]: shards with a ledger in build/cosim/
## (a rerun on unchanged code reads it; docs/cosim.md)
CLUSTER ?= local:2
verify-exhaustive: $(STAMP)
	$(OCTO) cosim --spec paper --fixed golden/configs/paper-q.toml --exhaustive --cluster $(CLUSTER)
	$(OCTO) cosim --spec paper --fixed golden/configs/paper-q-wavg.toml --exhaustive --cluster $(CLUSTER)

## make verify-matrix: every operator combination (140 small cores: AND x implication x
## aggregation x defuzzifier, OR / NOT / weights, wavg, Sugeno; 8-bit exhaustive and 12-bit
## random) spec -> fixed -> RTL -> cosim, a planted one-LSB constant caught in each; the
## short set of 14 runs in make test (tests/test_fuzzy_matrix.py)
verify-matrix: $(STAMP)
	$(BIN)/python -m octofuzz.sim.fuzzy_matrix --jobs 2 --out build/matrix

## make pynq-venv: build/pynq-venv for tests/test_driver_pynq.py (pynq 4.0 needs numpy < 2)
pynq-venv: build/pynq-venv/.installed-stamp

build/pynq-venv/.installed-stamp: tests/pynq-venv.txt
	$(PYTHON) -m venv build/pynq-venv
	build/pynq-venv/bin/python -m pip install --quiet -r tests/pynq-venv.txt
	touch $@

clean:
	rm -rf build
