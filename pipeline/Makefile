# gouge workflow. From the repository root:
#   make -C pipeline                          # deps + build + demo pipeline into runs/demo/
#   make -C pipeline test                     # deps + build + the whole test suite
#   make -C pipeline CONFIG=configs/paper.toml  # the paper scene into runs/paper/
#   make -C pipeline shear                    # rerun one stage (and what it needs)
#   make -C pipeline -n                       # show the plan
#   make -C pipeline sweep SWEEP=configs/sweep-demo.toml  # a study into runs/sweep-demo/
# A stage reruns when its input checkpoint, its config sections or its program change.

ROOT    := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
CONFIG  ?= configs/demo.toml
CONFIG_PATH := $(abspath $(if $(filter /%,$(CONFIG)),$(CONFIG),$(ROOT)/$(CONFIG)))
NAME    := $(basename $(notdir $(CONFIG_PATH)))
RUN     ?= $(ROOT)/runs/$(NAME)
BUILD   ?= $(ROOT)/build
BIN     := $(BUILD)/bin
THREADS ?= 0
# One BLAS thread: the per-step pressure solves are small, and BLAS threads on top of
# OpenMP's fight for the two cores (measured: 10x slower solves with threaded BLAS).
export OPENBLAS_NUM_THREADS ?= 1
SET     ?=
FLAGS   := --config $(CONFIG_PATH) --threads $(THREADS) $(foreach s,$(SET),--set $(s))

# Debian 12 packages the build and the tests need (installed only when missing).
PACKAGES := cmake make g++ pkg-config libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev \
            libsuitesparse-dev libhdf5-dev libvtk9-dev libgtest-dev libtomlplusplus-dev \
            libcli11-dev libblas-dev libopenblas0-pthread \
            slurm-wlm munge python3-h5py python3-matplotlib python3-numpy
# Only for the YADE side-by-side benchmarks.
BENCH_PACKAGES := yade python3-h5py
# Only for `make tidy`.
TIDY_PACKAGES := clang-tidy

.PHONY: all deps bench-deps build test tidy generate compact shear inject post clean-run bench-yade \
        bench-yade-coupled \
        study sweep
all: post

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	else echo "deps: all packages present"; fi

bench-deps:
	@$(MAKE) --no-print-directory deps PACKAGES="$(BENCH_PACKAGES)"

build: deps
	@mkdir -p $(BUILD) && cmake -S $(ROOT) -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD)/configure.log 2>&1 || { cat $(BUILD)/configure.log; exit 1; }
	@cmake --build $(BUILD) -j$$(nproc)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$$(nproc) --timeout 900

# clang-tidy with the checks of .clang-tidy over every file the build compiles; any
# finding fails. Clang refuses two GCC-only tuning flags of the direct contact path,
# so the compile database it reads is the build's without them.
tidy: build
	@$(MAKE) --no-print-directory deps PACKAGES="$(TIDY_PACKAGES)"
	@mkdir -p $(BUILD)/tidy && sed 's/ -mno-avx256-split-unaligned-\(load\|store\)//g' \
	  $(BUILD)/compile_commands.json > $(BUILD)/tidy/compile_commands.json
	@run-clang-tidy -quiet -p $(BUILD)/tidy -j$$(nproc) '$(ROOT)/(common|stages|tests|bench)/'

# --- stamps: one file per stage holding its config sections in normal form, rewritten
# only when they change, so an edit to [inject] does not rerun shear. They are refreshed
# while the Makefile is read (so `make -n` shows the true plan), once the tools exist.
comma := ,
space := $(empty) $(empty)
STAGES := generate compact shear inject post
include $(ROOT)/pipeline/stage-sections.mk
STAMP = $(RUN)/.sections-$(1)
section_list = $(subst $(space),$(comma),$(strip $(SECTIONS_$(1))))
refresh_stamp = { $(BIN)/gouge-config $(FLAGS) --sections $(call section_list,$(1)) > $(call STAMP,$(1)).new \
  || { rm -f $(call STAMP,$(1)).new; false; }; } && { cmp -s $(call STAMP,$(1)).new $(call STAMP,$(1)) && rm $(call STAMP,$(1)).new || mv $(call STAMP,$(1)).new $(call STAMP,$(1)); }
ifneq ($(wildcard $(BIN)/gouge-config),)
ifneq ($(filter-out deps bench-deps build test clean-run bench-yade sweep,$(or $(MAKECMDGOALS),all)),)
STAMP_STATUS := $(shell mkdir -p $(RUN) && { $(foreach s,$(STAGES),$(call refresh_stamp,$(s)) &&) true; } 2>&1 || echo FAILED)
ifneq ($(findstring FAILED,$(STAMP_STATUS)),)
$(error $(filter-out FAILED,$(STAMP_STATUS)))
endif
endif
endif
# On a fresh clone the tools are built first; then the stamps are made here.
$(RUN)/.sections-%: | build $(RUN)
	@$(call refresh_stamp,$*)

$(RUN):
	@mkdir -p $@

generate: $(RUN)/generate.h5
compact: $(RUN)/compact.h5
shear: $(RUN)/shear.h5
inject: $(RUN)/inject.h5
post: $(RUN)/post/.done

$(RUN)/generate.h5: $(call STAMP,generate) $(BIN)/gouge-generate
	$(BIN)/gouge-generate $(FLAGS) --out $@

$(RUN)/compact.h5: $(RUN)/generate.h5 $(call STAMP,compact) $(BIN)/gouge-compact
	$(BIN)/gouge-compact $(FLAGS) --in $< --out $@

$(RUN)/shear.h5: $(RUN)/compact.h5 $(call STAMP,shear) $(BIN)/gouge-shear
	$(BIN)/gouge-shear $(FLAGS) --in $< --out $@

$(RUN)/inject.h5: $(RUN)/shear.h5 $(call STAMP,inject) $(BIN)/gouge-inject
	$(BIN)/gouge-inject $(FLAGS) --in $< --out $@

# gouge-post writes the VTK files, then the figure scripts (docs/figures.md) the PNGs; the
# slice figures need the creep and rupture snapshots (an injection that never slipped has none).
PYTHON  := /usr/bin/python3
FIG     := $(ROOT)/scripts/figures
FIG_SCRIPTS := $(wildcard $(FIG)/*.py)
$(RUN)/post/.done: $(RUN)/inject.h5 $(call STAMP,post) $(BIN)/gouge-post $(FIG_SCRIPTS)
	$(BIN)/gouge-post $(FLAGS) --in $< --out $(RUN)/post
	@if ls $(RUN)/inject-creep-*kPa.h5 > /dev/null 2>&1 && [ -f $(RUN)/inject-rupture.h5 ]; then \
	  echo "$(PYTHON) $(FIG)/slices.py --stem $(RUN)/inject --out $(RUN)/post"; \
	  $(PYTHON) $(FIG)/slices.py --stem $(RUN)/inject --out $(RUN)/post; \
	else echo "post: no creep or rupture snapshot beside $(RUN)/inject.h5: no slice figures"; fi
	$(PYTHON) $(FIG)/injection_series.py $(RUN)/inject.csv --out $(RUN)/post/injection-series.png \
	  --snapshots $$(ls $(RUN)/inject-start.h5 $(RUN)/inject-creep-*kPa.h5 $(RUN)/inject-rupture.h5 2>/dev/null)
	$(PYTHON) $(FIG)/injection_start.py $(RUN)/inject.csv --out $(RUN)/post/injection-start.png
	$(PYTHON) $(FIG)/shear_series.py $(RUN)/shear.csv --out $(RUN)/post/shear-series.png
	@touch $@

$(BIN)/%: | build ;

# --- accuracy against cost (issue 7): sweeps on the scene's own compacted and sheared
# checkpoints (made first if needed); the table and figures go to STUDY_OUT, the runs to
# $(RUN)/study. Demo size: about half an hour on one core. Paper size:
#   make -C pipeline study CONFIG=configs/paper.toml STUDY_OUT=docs/study-paper
# STUDY_SEEDS="2 3" adds replicate shears of the scene with those [sample] seeds (made in
# $(RUN)-seed2/ ...): every injection run is repeated on each, and each error is set
# against the reference's scatter between the seeds.
STUDY_OUT   ?= $(ROOT)/docs/study
STUDY_FLAGS ?=
STUDY_SEEDS ?=
STUDY_REPLICATES := $(foreach n,$(STUDY_SEEDS),$(RUN)-seed$(n)/shear.h5)
study: $(RUN)/shear.h5 $(STUDY_REPLICATES) $(BIN)/gouge-study
	$(BIN)/gouge-study $(FLAGS) --compact $(RUN)/compact.h5 --shear $(RUN)/shear.h5 \
	  $(STUDY_REPLICATES) --work $(RUN)/study --out $(call root_path,$(STUDY_OUT)) $(STUDY_FLAGS)
	$(PYTHON) $(FIG)/study.py $(call root_path,$(STUDY_OUT))/study.csv

# A replicate's chain is this Makefile's own, in its folder, with its seed set.
.PHONY: replicate-always
$(RUN)-seed%/shear.h5: replicate-always | build
	$(MAKE) --no-print-directory shear RUN=$(RUN)-seed$* SET="$(SET) sample.seed=$*"

clean-run:
	rm -rf $(RUN)

# --- studies (issue 24, docs/sweeps.md): gouge-sweep plans, runs and collects a sweep spec
# into SWEEP_OUT: the points' shared stage instances, results.csv, summary.csv, results.png.
# Local engine by default (make -j, cores / cpus_per_task jobs, each pinned to its cores);
# a spec with engine kind "slurm" (or SWEEP_FLAGS=--engine=slurm) submits job arrays and
# waits for them. Rerunning runs only what is missing, failed or changed.
SWEEP       ?= configs/sweep-demo.toml
SWEEP_OUT   ?= $(ROOT)/runs/$(basename $(notdir $(SWEEP)))
SWEEP_FLAGS ?=
SWEEP_ARGS   = $(call root_path,$(SWEEP)) --out $(call root_path,$(SWEEP_OUT)) $(SWEEP_FLAGS)
sweep: build
	$(BIN)/gouge-sweep plan $(SWEEP_ARGS)
	$(BIN)/gouge-sweep run $(SWEEP_ARGS) --wait
	$(BIN)/gouge-sweep collect $(SWEEP_ARGS)

# --- YADE side-by-side benchmark (never part of `test` or CI): gouge's bench-dem_shear,
# bench-pfv and gouge-inject against YADE 2023.02a (Debian's `yade`) on the same
# checkpoint, one program at a time, printing the ratios. Slow on YADE's side (minutes).
#   make -C pipeline bench-yade YADE_CHECKPOINT=runs/paper/shear.h5 [YADE_THREADS=1,2]
YADE_CHECKPOINT ?= $(ROOT)/runs/paper/shear.h5
YADE_CONFIG     ?= $(ROOT)/configs/paper.toml
YADE_THREADS    ?= 1,2
YADE_FLAGS      ?=
root_path = $(abspath $(if $(filter /%,$(1)),$(1),$(ROOT)/$(1)))
bench-yade: bench-deps build
	/usr/bin/python3 $(ROOT)/bench/yade/compare.py $(call root_path,$(YADE_CHECKPOINT)) \
	  --config $(call root_path,$(YADE_CONFIG)) --threads $(YADE_THREADS) --bin $(BIN) $(YADE_FLAGS)

# Coupled steps over windows that hold remeshes, each program with and without its
# background remesh, alternated (bench/yade/compare_coupled.py; docs/performance.md):
#   make -C pipeline bench-yade-coupled [YADE_FLAGS="--interval 600 --window 1200 --lag 200"]
bench-yade-coupled: bench-deps build
	/usr/bin/python3 $(ROOT)/bench/yade/compare_coupled.py $(call root_path,$(YADE_CHECKPOINT)) \
	  --config $(call root_path,$(YADE_CONFIG)) --threads $(YADE_THREADS) --bin $(BIN) $(YADE_FLAGS)
