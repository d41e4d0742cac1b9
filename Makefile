# aeolian: the two set-up commands are `make run` (the main job) and `make test` (every test).
CARGO ?= cargo
BIN := target/release/aeolian

.PHONY: all build run test bench study

all: build

build:
	$(CARGO) build --release --workspace

## The main job: the paper's Table III conditions on the embedded default scene, local files only.
run: build
	python3 scripts/table3.py $(BIN) results/table3

## Every test, in release mode (the physics tests need it).
test: build
	$(CARGO) test --release --workspace

## Speed: particle-steps/s against the plain reference step, and with dampers against without.
bench:
	$(CARGO) bench -p aeolian-solver --bench step

## Long studies, out of the default test set: speed against error over element length.
study: build
	python3 scripts/mesh_study.py $(BIN)
