# The pipeline: simulate -> analyse -> fit -> plot, one Make target per file, every recipe through
# the event log (pipeline/provenance/step.py). Included by the top-level Makefile; PRESET selects the runs.
PRESET ?= paper
# Taken as text: a command-line PRESET='$(shell …)' is a name to refuse, not a function to call.
override PRESET := $(value PRESET)
PY := /usr/bin/python3
# The pipeline is a Python package (pipeline/__init__.py): its programs run as `$(PY) -m pipeline.…`
# and the figure scripts import it, from the repository's root.
export PYTHONPATH := $(CURDIR)$(if $(PYTHONPATH),:$(PYTHONPATH))
RUNS_DIR := data/runs/$(PRESET)
# Where runs, results, figures and the event log go (the binaries stay in BUILD): on a cluster, a
# scratch file system that every node sees.
WORK ?= $(BUILD)
SIM_DIR := $(WORK)/runs/$(PRESET)
FIG_DIR := $(WORK)/figures/$(PRESET)
EVENTS := $(WORK)/events-$(PRESET).jsonl
# PRESET names a file data/presets/NAME.toml, by its name alone (no '/', no '..', one word): what it
# names is read, and runs are written under data/runs/NAME only.
PRESETS := $(filter-out channel,$(basename $(notdir $(wildcard data/presets/*.toml))))
ifneq ($(words $(PRESET))$(filter-out $(PRESETS),$(PRESET)),1)
$(error no preset '$(PRESET)' (PRESET is the name of a file data/presets/NAME.toml); the presets are: $(PRESETS))
endif
# Not -include: a preset that cannot be turned into runs (bad TOML, a name used twice, no such preset)
# must stop make, not leave it on a stale run list.
include $(RUNS_DIR)/runs.mk
# Committed results (data/results/PRESET) are used once every run of the preset is in: figures redraw
# without simulating (SIMULATE=1: simulate and analyse afresh in WORK instead).
COMMITTED_RUNS := $(wildcard $(foreach r,$(PRESET_RUNS),data/results/$(PRESET)/$(r)/summary.csv))
COMMITTED := $(if $(SIMULATE),,$(if $(filter $(words $(PRESET_RUNS)),$(words $(COMMITTED_RUNS))),all))
RES_DIR := $(if $(COMMITTED),data/results/$(PRESET),$(WORK)/results/$(PRESET))
# A preset whose campaign is under way (some runs committed, not all of them): `make figures` would
# simulate every run in one go; it stops instead and points to the campaign. `make check-published`
# then checks the committed runs so far.
CAMPAIGN_PART := $(if $(COMMITTED)$(SIMULATE),,$(wildcard data/results/$(PRESET)/*/summary.csv \
  data/campaign/$(PRESET)/*/checkpoint.h5))
CHECK_DIR := $(if $(CAMPAIGN_PART),data/results/$(PRESET),$(RES_DIR))
ifneq ($(CAMPAIGN_PART),)
ifneq ($(filter figures,$(MAKECMDGOALS)),)
$(error the $(PRESET) preset's campaign is under way ($(words $(wildcard data/results/$(PRESET)/*/summary.csv)) runs \
  committed in data/results/$(PRESET)): its figures come once every run is done (a group's fits once its runs are). `make campaign \
  PRESET=$(PRESET) HOURS=h` continues it, `make campaign-status PRESET=$(PRESET)` says how far it is, `make \
  check-published PRESET=$(PRESET)` checks the runs done so far, `make figures-so-far PRESET=$(PRESET)` draws them;\
  SIMULATE=1 simulates every run here in one go)
endif
endif
# Committed results are checked against the hashes their logs give before anything reads them
# (pipeline/provenance/committed.py, docs/reliability.md); EDITED=1 reads an edited copy on purpose: the files are
# named as warnings, and the check table says it was made from them.
EDITED_FLAG := $(if $(EDITED),--accept-edited)
COMMITTED_DIR := $(if $(COMMITTED),$(RES_DIR),data/results/$(PRESET))
COMMITTED_VERIFIED := $(if $(wildcard $(COMMITTED_DIR)/*/events.jsonl),$(WORK)/committed-$(PRESET)$(if $(EDITED),-edited).verified)
STEP = $(PY) -m pipeline.provenance.step --log $(EVENTS) --binaries $(BUILD)/bin
$(WORK)/committed-$(PRESET).verified $(WORK)/committed-$(PRESET)-edited.verified: $(shell find $(COMMITTED_DIR) -type f 2>/dev/null)
	@mkdir -p $(WORK)
	@$(STEP) --name verify-committed:$(PRESET) --no-replay "a check of the committed files, made again by every make that reads them" \
	  --touch $@ -- $(PY) -m pipeline.provenance.committed verify $(COMMITTED_DIR) $(EDITED_FLAG)
# OpenMP threads per simulation (results do not depend on it); with `make -j2`, SIM_THREADS=1.
SIM_THREADS ?= $(JOBS)
# A progress line per simulation every 30 s, labelled with the run's name (SIM_PROGRESS=--quiet: none).
SIM_PROGRESS ?= --progress-every 30

SIM := $(BUILD)/bin/flatchute-sim
ANALYZE := $(BUILD)/bin/flatchute-analyze
FIT := $(BUILD)/bin/flatchute-fit
# A campaign's programs stay the build it started with until its runs finish (docs/reproducibility.md):
# what it runs through Make (a finished run's analysis, campaign-commit's fits) passes PROGRAMS=pinned,
# which takes the binaries as they are instead of rebuilding them from a tree that may have changed since.
ifeq ($(PROGRAMS),pinned)
$(SIM) $(ANALYZE) $(FIT):
	@echo "error: $@ is missing, and PROGRAMS=pinned takes the build as it is: make programs BUILD=$(BUILD) first" >&2; exit 1
else
$(SIM) $(ANALYZE) $(FIT): programs
endif

# Run descriptions, regenerated when the preset changes (files are rewritten only if they differ, so that
# a run whose description is the same is not redone; runs.mk is touched, so that it is newer than the preset).
$(RUNS_DIR)/runs.mk: data/presets/$(PRESET).toml pipeline/make_runs.py
	$(STEP) --name runs:$(PRESET) --in data/presets/$(PRESET).toml --out-dir $(RUNS_DIR) -- $(PY) -m pipeline.make_runs $(PRESET)
	@touch $@

## runs: the preset's run descriptions (data/runs/PRESET/) from data/presets/PRESET.toml
runs: $(RUNS_DIR)/runs.mk

# simulate: the run directory, resumed from its checkpoint after a crash or a stop. A finished run whose
# description has changed since, or whose marker NAME.done was deleted, is redone from the start.
$(SIM_DIR)/%.done: $(RUNS_DIR)/%.toml | $(SIM)
	@mkdir -p $(SIM_DIR)
	@if [ -e $@ ]; then echo "$*: its description changed since it finished: rerunning it"; rm -rf $(SIM_DIR)/$* $@; fi
	@if [ -e $(SIM_DIR)/$*/finished.txt ]; then echo "$*: its marker was deleted: rerunning it from the start"; rm -rf $(SIM_DIR)/$*; fi
	$(STEP) --name simulate:$* --in $< --out-dir $(SIM_DIR)/$* --config $(SIM_DIR)/$*/config.toml \
	  --keep-on-failure --touch $@ --done-file $(SIM_DIR)/$*/finished.txt -- \
	  $(SIM) --config $< --out $(SIM_DIR)/$* --resume $(SIM_PROGRESS) --label $* --threads $(SIM_THREADS)

# Every run's marker, named here so that Make does not take the markers for intermediate files: it
# keeps them, and a deleted one is simulated again, and what follows from it redone. (A bare
# `.SECONDARY:` kept them too, but left a deleted marker deleted: nothing was rerun.)
SIM_DONE := $(foreach r,$(PRESET_RUNS),$(SIM_DIR)/$(r).done)
## simulations: simulate every run of PRESET that is missing or out of date
simulations: $(SIM_DONE)

# analyse: fields, profiles, scalars of one run.
$(WORK)/results/$(PRESET)/%/summary.csv: $(SIM_DIR)/%.done | $(ANALYZE)
	$(STEP) --name analyse:$* --in $(SIM_DIR)/$*/config.toml --in $(SIM_DIR)/$*/series.csv \
	  --out $@ --out-dir $(WORK)/results/$(PRESET)/$* -- \
	  $(ANALYZE) $(SIM_DIR)/$* --out $(WORK)/results/$(PRESET)/$* --window $(PRESET_WINDOW)

# fit: one set of fits per group of runs that is a sweep in θ (main = the paper's sweep; PRESET_FITTED).
summaries = $(foreach r,$(PRESET_GROUP_$(1)),$(RES_DIR)/$(r)/summary.csv)
define fit_group
$(WORK)/results/$(PRESET)/fits-$(1)/fits.csv: $(call summaries,$(1)) | $(FIT) $(COMMITTED_VERIFIED)
	$$(STEP) --name fit:$(1) $(foreach s,$(call summaries,$(1)),--in $(s)) --out $$@ \
	  --out-dir $(WORK)/results/$(PRESET)/fits-$(1) -- \
	  $(FIT) $(foreach r,$(PRESET_GROUP_$(1)),$(RES_DIR)/$(r)) $(PRESET_FIT_$(1)) --out $(WORK)/results/$(PRESET)/fits-$(1)
endef
$(foreach g,$(PRESET_FITTED),$(eval $(call fit_group,$(g))))

FITS := $(foreach g,$(PRESET_FITTED),$(RES_DIR)/fits-$(g)/fits.csv)
MAIN_SUMMARIES := $(call summaries,main)

# plot: one target per figure of the paper, PNG and PDF (paper_figures/NAME.py).
FIGURES := kinetic_energy packing_fraction_z packing_fraction_map wall_friction_z pressure_z base_pressure_y \
  velocity_y velocity_z bagnold_collapse temperature_z temperature_y flow_temperature_map inertial_number_z \
  bagnold_ratio mu_i wall_friction_table regime_diagram comparison_groups
FIGURE_FILES := $(foreach f,$(FIGURES),$(FIG_DIR)/$(f).png)
FIGURE_ARGS = --results $(RES_DIR) --manifest $(RUNS_DIR)/manifest.csv --layered '$(PRESET_LAYERED)' \
  --convective '$(PRESET_CONVECTIVE)'

$(FIG_DIR)/%.png: paper_figures/%.py paper_figures/common.py $(MAIN_SUMMARIES) $(RES_DIR)/fits-main/fits.csv | figure-deps $(COMMITTED_VERIFIED)
	@mkdir -p $(FIG_DIR)
	$(STEP) --name plot:$* --in $< $(foreach s,$(MAIN_SUMMARIES),--in $(s)) --out $@ --out-prefix $(FIG_DIR)/$* -- \
	  $(PY) $< $(FIGURE_ARGS) --out $(FIG_DIR)/$*

## figures: every figure of the paper for PRESET (from the committed results when complete; SIMULATE=1 simulates)
figures: $(FIGURE_FILES) $(FITS)
	@$(PY) -m pipeline.report.summary --results $(RES_DIR) --manifest $(RUNS_DIR)/manifest.csv --figures $(FIG_DIR)

## figure-deps: install Debian's Python with matplotlib, numpy, h5py, pandas when missing
figure-deps:
	@$(PY) -c "import matplotlib, numpy, h5py, pandas" 2>/dev/null || pipeline/install-deps.sh --figures

# figures-so-far: while a campaign is under way, every figure from the runs committed so far, into
# data/results/PRESET/figures/ (pipeline/report/figures_so_far.py).
## figures-so-far: while a campaign is under way, every figure from the runs committed so far
figures-so-far: programs figure-deps $(COMMITTED_VERIFIED)
	$(STEP) --name figures-so-far:$(PRESET) $(foreach s,$(wildcard data/results/$(PRESET)/*/summary.csv),--in $(s)) \
	  --out-dir data/results/$(PRESET)/figures -- \
	  $(PY) -m pipeline.report.figures_so_far --preset $(PRESET) --build $(BUILD) --work $(WORK)

## sensitivity-figures: the sensitivity campaign beside the paper's (seed spread, variants, θ_min by setup; local order)
SENSITIVITY_FIGURES ?= data/results/sensitivity/figures
SPREAD_FIGURE := $(SENSITIVITY_FIGURES)/spread
LOCAL_ORDER_FIGURE := $(SENSITIVITY_FIGURES)/local_order
sensitivity-figures: figure-deps
	@mkdir -p $(dir $(SPREAD_FIGURE))
	$(STEP) --name sensitivity-figures --in data/sensitivity-questions.toml \
	  $(foreach s,$(wildcard data/results/paper/*/summary.csv data/results/sensitivity/*/summary.csv),--in $(s)) \
	  --out $(SPREAD_FIGURE).png --out $(SPREAD_FIGURE).pdf -- \
	  $(PY) paper_figures/sensitivity_spread.py --results data/results/paper --manifest data/runs/paper/manifest.csv \
	  --sensitivity data/results/sensitivity --sensitivity-manifest data/runs/sensitivity/manifest.csv \
	  --questions data/sensitivity-questions.toml --out $(SPREAD_FIGURE)
	$(if $(wildcard $(LOCAL_ORDER)),$(STEP) --name local-order-figure --in $(LOCAL_ORDER) \
	  --out $(LOCAL_ORDER_FIGURE).png --out $(LOCAL_ORDER_FIGURE).pdf -- \
	  $(PY) paper_figures/local_order.py --table $(LOCAL_ORDER) \
	  --manifest data/runs/paper/manifest.csv data/runs/sensitivity/manifest.csv --out $(LOCAL_ORDER_FIGURE))

# check-published: the table on the screen and in RES_DIR/check-published.md, each FAIL explained by
# data/results/PRESET/explanations.toml when it has a line for it.
EXPLANATIONS := data/results/$(PRESET)/explanations.toml
# The paper's table also gains what the sensitivity campaign measured on each row (its committed runs,
# data/sensitivity-questions.toml; pipeline/report/sensitivity_verdicts.py).
SENSITIVITY := $(if $(filter paper,$(PRESET)),$(wildcard data/results/sensitivity/*/summary.csv))
LOCAL_ORDER := data/results/local-order.csv
## check-published: every claim of the paper against ours (data/results/PRESET/check-published.md, docs/check.md)
# Through the event log like every step: its exit status 1 (a row failed) is its verdict, not a failure.
check-published: $(if $(CAMPAIGN_PART),figure-deps,figures)
	$(STEP) --name check-published:$(PRESET) --ok-status 1 --in data/published.toml \
	  $(foreach s,$(wildcard $(CHECK_DIR)/*/summary.csv) $(SENSITIVITY),--in $(s)) \
	  $(if $(SENSITIVITY),--in data/sensitivity-questions.toml $(if $(wildcard $(LOCAL_ORDER)),--in $(LOCAL_ORDER))) --out $(CHECK_DIR)/check-published.md -- \
	  $(PY) -m pipeline.report.check_published --results $(CHECK_DIR) --manifest $(RUNS_DIR)/manifest.csv \
	  --published data/published.toml --markdown $(CHECK_DIR)/check-published.md $(EDITED_FLAG) \
	  $(if $(wildcard $(EXPLANATIONS)),--explanations $(EXPLANATIONS)) \
	  $(if $(SENSITIVITY),--sensitivity data/results/sensitivity data/runs/sensitivity/manifest.csv \
	  data/sensitivity-questions.toml)

# local-order: the local order (flatchute-bond-order) of the last snapshots of committed runs simulated on
# this machine, RUNS="WORK/runs/PRESET/RUN ..." (each snapshot checked against the run's logged SHA-256),
# into one table that the check's crystallisation claim reads (docs/analysis.md, "Local order").
## local-order: crystal-like fractions of committed runs' snapshots (RUNS=run directories; docs/analysis.md)
local-order: programs
	@test -n "$(RUNS)" || { echo 'make local-order: RUNS="WORK/runs/PRESET/RUN ..." (run directories with snapshots)' >&2; exit 2; }
	$(STEP) --name local-order --out $(LOCAL_ORDER) -- \
	  $(PY) -m pipeline.report.local_order --build $(BUILD) --out $(LOCAL_ORDER) $(RUNS)

# audit: a committed campaign (data/results/PRESET) on any clone: its trace, every derived file made
# again, and REPLAY=NAME,... (default: the cheapest runs, 10 minutes of one core by their cost.csv; none) simulated again from
# t = 0 (AUDIT_THREADS threads each, default every core), ENGINE=COMMIT with that commit's engine; the
# report in WORK/audit-PRESET.md (AUDIT_REPORT=FILE elsewhere, e.g. data/results/PRESET/audit.md to commit). Then, when this machine has an event log of
# the preset, its steps replayed with a fresh build. AUDIT_KEEP=DIR keeps the replays there: one stopped
# (SIGTERM, Ctrl-C) is resumed from its checkpoint by the next make audit with the same AUDIT_KEEP.
REPLAY ?= cheapest
AUDIT_REPORT ?= $(WORK)/audit-$(PRESET).md
## audit: a committed campaign's trace, derived files made again, REPLAY=runs simulated again; the local log replayed
audit: programs figure-deps
	$(if $(wildcard data/results/$(PRESET)/*/events.jsonl),$(STEP) --name audit:$(PRESET) --ok-status 1 \
	  --no-replay "an audit's verdict on the other steps" $(foreach e,$(wildcard data/results/$(PRESET)/*/events.jsonl),--in $(e)) \
	  --out $(AUDIT_REPORT) -- $(PY) -m pipeline.provenance.audit_committed --preset $(PRESET) \
	  --build $(BUILD) --replay $(REPLAY) $(if $(ENGINE),--engine $(ENGINE)) $(if $(AUDIT_THREADS),--threads $(AUDIT_THREADS)) \
	  $(if $(AUDIT_KEEP),--keep $(AUDIT_KEEP)) --report $(AUDIT_REPORT))
	$(if $(wildcard $(EVENTS)),$(PY) -m pipeline.provenance.audit --log $(EVENTS) --build $(BUILD) --work $(WORK))

# record-replays: the runs that committed audit reports (REPORTS=data/results/PRESET/audit-RUN.md ...)
# replayed from t = 0 to a match, logged as replay:RUN in data/results/PRESET/RUN/events.jsonl with the
# SHA-256 of the files they matched: a later make audit, which does not replay them, says so.
## record-replays: log in each run's events.jsonl that a committed audit report (REPORTS=...) replayed it to a match
record-replays:
	$(if $(REPORTS),,$(error REPORTS=data/results/$(PRESET)/audit-RUN.md ... is needed: the committed audit reports to record))
	$(STEP) --name record-replays:$(PRESET) --no-replay "records what committed reports found; its time is the record's" \
	  $(foreach r,$(REPORTS),--in $(r)) --out-dir data/results/$(PRESET) --keep-on-failure -- \
	  $(PY) -m pipeline.provenance.committed record-replays data/results/$(PRESET) $(REPORTS)

# verify: only the files on disk against the event log's SHA-256 (fast).
## verify: committed results and the files the event log names, against their logged SHA-256
verify:
	$(if $(wildcard data/results/$(PRESET)),$(PY) -m pipeline.provenance.committed verify data/results/$(PRESET))
	$(if $(wildcard $(EVENTS)),$(PY) -m pipeline.provenance.audit --log $(EVENTS) --build $(BUILD) --work $(WORK) --verify-only)

.PHONY: runs simulations figures figure-deps figures-so-far sensitivity-figures check-published local-order audit record-replays verify

# bench: flatchute against LAMMPS on the paper's channel (docs/performance.md). BASELINE=DIR: a build
# of other code (its bin/flatchute-sim) timed beside ours in every round, for a change's before and after.
BASELINE ?=
REPEATS ?= 5
## bench: flatchute against LAMMPS on the paper's channel (docs/performance.md; BASELINE=DIR for a before)
bench: build
	@pipeline/install-deps.sh --bench --figures
	$(STEP) --name bench --no-replay "timings: a measurement of this machine, not a derivation" --out $(BUILD)/bench/latest.json -- \
	  $(PY) -m pipeline.bench.run_bench --build $(BUILD) --repeats $(REPEATS) $(if $(BASELINE),--baseline $(BASELINE))

.PHONY: bench

# compare-lammps: the two codes from the same states, and each contact-model reading alone
# (docs/fidelity.md). Runs what is missing (resumable; MINUTES sets a deadline, NICE the runs' CPU
# priority beside a campaign), then the report and the finished runs' maps. (The report's inputs are
# listed by the shell as its line runs, after the runs' line: Make would list them before it.)
MINUTES ?= 0
NICE ?= 0
FIDELITY := docs/fidelity
## compare-lammps: the two codes from the same states, and each contact reading alone (docs/fidelity.md)
compare-lammps: programs
	@pipeline/install-deps.sh --bench --figures
	$(STEP) --name compare-lammps:run --no-replay "simulations of both codes, hours; their series are the report's inputs" \
	  --out-dir $(FIDELITY)/series --keep-on-failure -- $(PY) -m pipeline.comparison.runner run --deadline-minutes $(MINUTES) --nice $(NICE)
	$(STEP) --name compare-lammps:report $$(for s in $(FIDELITY)/series/*.csv; do printf -- '--in %s ' "$$s"; done) \
	  $(foreach f,table.md parting.md vx_t.png,--out $(FIDELITY)/$(f)) -- $(PY) -m pipeline.comparison.runner report
	$(STEP) --name compare-lammps:maps --out $(FIDELITY)/maps.md -- $(PY) -m pipeline.comparison.runner maps

.PHONY: compare-lammps

# campaign: a preset's simulations in resumable segments, each analysed when it finishes; campaign-commit
# copies the results and the unfinished runs' checkpoints into data/. On this machine two at a time
# until HOURS from now; with SCHEDULER=slurm one batch job per run (SLURM_TIME each, resubmitted until
# done; SLURM_PARTITION, SLURM_ACCOUNT and SLURM_WAIT=--wait as the cluster needs). GROUPS=a,b: only those
# groups' runs (a second campaign beside one whose runs in flight stay on the build they started with);
# the runs start longest first by make campaign-estimate's model (ORDER=preset: in the preset's order).
# RERUN=a,b: those committed runs simulated again from t = 0 (made from a dirty tree, say); campaign-commit
# then replaces each whole, with only its new events. SILENT=s: seconds without output or CPU after which
# a simulation is called hung, killed and resumed (default 600; docs/reliability.md).
HOURS ?= 1
SCHEDULER ?= local
SLURM_TIME ?= 04:00:00
SLURM_GRACE ?= 300
CAMPAIGN = $(PY) -m pipeline.campaign $(1) --preset $(PRESET) --build $(BUILD) --work $(WORK) --scheduler $(SCHEDULER)
CAMPAIGN_RUN := $(if $(filter slurm,$(SCHEDULER)),--time $(SLURM_TIME) --grace $(SLURM_GRACE) \
  $(if $(SLURM_PARTITION),--partition $(SLURM_PARTITION)) $(if $(SLURM_ACCOUNT),--account $(SLURM_ACCOUNT)) $(SLURM_WAIT),--hours $(HOURS)) \
  $(if $(GROUPS),--groups $(GROUPS)) $(if $(ORDER),--order $(ORDER)) $(if $(RERUN),--rerun $(RERUN)) \
  $(if $(SILENT),--silent $(SILENT))
## campaign: a long preset in resumable chunks: HOURS=h, GROUPS=a,b, ORDER=preset, RERUN=a,b, SCHEDULER=slurm
campaign: programs runs
	@$(PY) -c "import h5py" 2>/dev/null || pipeline/install-deps.sh --figures
	$(call CAMPAIGN,run) $(CAMPAIGN_RUN)
## campaign-status: each run of a campaign: state, simulated time, hours left
campaign-status:
	@$(call CAMPAIGN,status)
# campaign-estimate: each run's particle-steps and hours and the makespan on CORES cores, predicted from
# the committed campaigns' measured runs (pipeline/campaign/cost.py; REFERENCE="DIR ..." other ones than the
# paper and sensitivity campaigns; CHECK=1 also predicts each of those from the others, against its
# cost.csv; MEASURED=1 each committed run of PRESET from the others, against its own).
CORES ?= 2
## campaign-estimate: each run's cost and the makespan on CORES cores, from the committed campaigns' measured runs
campaign-estimate: runs
	@$(PY) -m pipeline.campaign.cost --preset $(PRESET) --cores $(CORES) $(if $(CHECK),--check) \
	  $(if $(MEASURED),--measured data/results/$(PRESET)) $(if $(REFERENCE),--reference $(REFERENCE))
## campaign-commit: copy a campaign's finished runs and progress into data/ to be committed
# Logged, not replayed: what it copies are the runs, whose own events.jsonl `make audit` traces and replays.
campaign-commit:
	@$(PY) -c "import h5py" 2>/dev/null || pipeline/install-deps.sh --figures
	$(STEP) --name campaign-commit:$(PRESET) --no-replay "copies a campaign's runs into data/ (make audit traces each run's own log)" \
	  --out-dir data/results/$(PRESET) --out-dir data/campaign/$(PRESET) --keep-on-failure -- $(call CAMPAIGN,commit)

.PHONY: campaign campaign-status campaign-commit campaign-estimate

# crate: the event log's provenance as an RO-Crate 1.1 (ro-crate-metadata.json at the repository root).
## crate: the event log as an RO-Crate 1.1 (ro-crate-metadata.json), validated
crate:
	@test -e $(EVENTS) || { echo "error: no event log $(EVENTS): run \`make figures PRESET=$(PRESET)\` first" >&2; exit 2; }
	$(STEP) --name crate:$(PRESET) --in $(EVENTS) --out ro-crate-metadata.json -- $(PY) -m pipeline.provenance.crate --log $(EVENTS)
	$(PY) -m pipeline.provenance.crate --log $(EVENTS) --check

.PHONY: crate
