# rskills — the user's entry points. `make figures` reproduces every figure; `make test` runs the tests.
# Both create .venv in the checkout on first use.

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
DEV    := $(VENV)/.installed-dev
BENCH  := $(VENV)/.installed-bench
RAY    := $(VENV)/.installed-ray

# One BLAS/OpenMP thread per process: sweeps run one process per core.
export OMP_NUM_THREADS      := 1
export OPENBLAS_NUM_THREADS := 1
export MKL_NUM_THREADS      := 1
# No screen here: dm_control imports a GL backend even when nothing renders.
export MUJOCO_GL            ?= egl

RUNS    := results/runs
FIGDIR  := results/figures
# Figures whose capability exists; each is drawn from results/runs/<fig>/default/log.mcap.
FIGURES := fig2 fig3 fig4 fig5 fig6 fig7 fig8 fig9 fig11
# Studies the thesis describes without a figure; drawn the same way.
STUDIES := sparsification lambda_sweep tracking
# Beyond the thesis: Fig. 9's loop with one change chosen on the validation set (README, "The protocol").
BEYOND := beyond
# Figures drawn from every job of a sweep (results/runs/<name>/sweep/*) rather than from one run.
SWEEPS := fig9 lambda_sweep $(BEYOND)

LAUNCHER ?= joblib
LAMBDAS  ?= 0.01,0.1,1.0,2.0
SEEDS    ?= 0,1,2,3,4
RUN ?=
SAVE ?=
TRIAL ?=
# Where the live viewer (RERUN=live, make replay) listens: this machine only unless you say otherwise.
RERUN_ADDR ?= 127.0.0.1:9876

.PHONY: test test-fast test-ray figures $(FIGURES) $(STUDIES) $(BEYOND) fig1 policy sweep validate play replay replay-shots \
	chromium-check thumbnails \
	bench bench-sweep clean-results venv lint

venv: $(DEV)

# The controller's compiled block loop is built against the installed mujoco (without a C++ compiler the build says
# so and the controller runs its Python loop: the same physics, slower).
$(DEV): pyproject.toml rskills/sim/native/block_loop.cc
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	$(PY) -m rskills.sim.native.build
	touch $@

$(BENCH): $(DEV)
	$(PY) -m pip install --quiet -e '.[dev,bench]'
	touch $@

# The ray extra (hydra-ray-launcher, Ray): for `LAUNCHER=ray`, `make test-ray` and `make bench-sweep`.
$(RAY): $(DEV)
	$(PY) -m pip install --quiet -e '.[dev,ray]'
	touch $@

test: $(DEV)
	$(PY) -m pytest -q

# The tests not marked slow (pytest -m "not slow"): under a minute.
test-fast: $(DEV)
	$(PY) -m pytest -q -m "not slow"

# The Ray launcher's tests (left out of `make test`: they need the ray extra).
test-ray: $(RAY)
	$(PY) -m pytest -q -m ray

lint: $(DEV)
	$(PY) -m ruff check rskills experiments tests hydra_plugins

# --- experiments and figures ------------------------------------------------------------------------
# A run is done when its experiment exits cleanly (an interrupted run keeps its readable log.mcap but no
# `done`, so the next `make` reruns it). A figure is redrawn from existing logs when its module changes.
# Static pattern rules, so that make treats the run stamps as real targets (a pattern-chained stamp would be an
# "intermediate" file, and a missing one would not rerun its experiment).
SINGLE_RUNS := $(filter-out $(SWEEPS),$(FIGURES) $(STUDIES))
RUN_STAMPS  := $(SINGLE_RUNS:%=$(RUNS)/%/default/done)
FIGURE_PNGS := $(SINGLE_RUNS:%=$(FIGDIR)/%.png)

$(RUN_STAMPS): $(RUNS)/%/default/done: | $(DEV)
	$(PY) -m experiments.run experiment=$*
	touch $@

$(FIGURE_PNGS): $(FIGDIR)/%.png: $(RUNS)/%/default/done rskills/figures/%.py | $(DEV)
	$(PY) -m rskills.figures $*

$(FIGURES) $(STUDIES) $(BEYOND): %: $(FIGDIR)/%.png

figures: $(FIGURES) $(STUDIES) $(BEYOND) fig1 policy
	@echo "figures in $(FIGDIR)/"

# Sweeps (4 lambdas x 5 seeds), one process per core with the joblib launcher (LAUNCHER=ray, submitit_local,
# submitit_slurm: README, "Sweeps"): Fig. 9 (the striker in the simulator, `make sweep`) and the lambda study of
# CrKR on the 6-D synthetic task. If a Fig. 9 job fails, rerunning the target resumes the sweep: finished jobs are
# skipped, interrupted ones continue from their last epoch (experiment.resume, see README). Whatever the jobs'
# outcome, the sweep's summary.csv lists them (finished, interrupted, failed, missing).
SWEEP_STAMPS := $(SWEEPS:%=$(RUNS)/%/sweep/done)

# Fig. 9 sweeps both state sources: the launch state (the thesis) and the EKF's estimate at the decision time.
SOURCES ?= launch,ekf
SWEEP_ARGS_fig9 := experiment.state_source=$(SOURCES)
# Beyond the thesis: λ = 1 alone (the λ chosen on validation), both state sources.
SWEEP_ARGS_beyond := experiment.state_source=$(SOURCES)
SWEEP_LAMBDAS_beyond := 1.0

$(SWEEP_STAMPS): $(RUNS)/%/sweep/done: | $(DEV) $(if $(filter ray,$(LAUNCHER)),$(RAY))
	$(PY) -m experiments.run -m experiment=$* learner.lam=$(or $(SWEEP_LAMBDAS_$*),$(LAMBDAS)) seed=$(SEEDS) \
		$(SWEEP_ARGS_$*) \
		hydra/launcher=$(LAUNCHER) logging.progress=false; status=$$?; \
		$(PY) -m rskills.figures.sweep_summary $(RUNS)/$*/sweep; exit $$status
	touch $@

sweep: $(RUNS)/fig9/sweep/done

# Fig. 9's loop judged on the 100-throw validation set (never the test or final set): the runs every choice of method
# and parameter is made on (README, "The protocol"). VALIDATE=<name> names the sweep (results/runs/validation/<name>),
# ARGS adds overrides, e.g. `make validate VALIDATE=all ARGS="experiment.learn_from=all" LAMBDAS=1.0 SOURCES=ekf`.
VALIDATE ?= default
ARGS ?=
validate: | $(DEV)
	$(PY) -m experiments.run -m experiment=fig9 experiment.evaluation=validation experiment.test_throws=100 \
		experiment.state_source=$(SOURCES) learner.lam=$(LAMBDAS) seed=$(SEEDS) experiment.record_trials=0 \
		experiment.record_last_epoch=false $(ARGS) hydra/launcher=$(LAUNCHER) logging.progress=false \
		hydra.sweep.dir=$(RUNS)/validation/$(VALIDATE); status=$$?; \
		$(PY) -m rskills.figures.sweep_summary $(RUNS)/validation/$(VALIDATE); exit $$status

$(SWEEPS:%=$(FIGDIR)/%.png): $(FIGDIR)/%.png: $(RUNS)/%/sweep/done rskills/figures/%.py | $(DEV)
	$(PY) -m rskills.figures $*

# One learning run of the striker (CrKR + QPMP + MuJoCo), written to results/runs/play/default with a Rerun file
# (RERUN=live streams to a viewer instead) and an MP4 of its last test trial, rendered by MuJoCo.
RERUN ?= file
PLAY_RUN := $(RUNS)/play/default
play: | $(DEV)
	$(PY) -m experiments.run experiment=play logging.rerun=$(RERUN) logging.rerun_addr=$(RERUN_ADDR)
	$(PY) -m rskills.figures video $(PLAY_RUN) --trial last

$(PLAY_RUN)/done: | $(DEV)
	$(MAKE) play

# Fig. 1 (a logged swing of `make play`, rendered by MuJoCo offscreen) and the learned policy of Fig. 9's
# lambda = 1, seed 0 run in Cartesian space.
$(FIGDIR)/fig1.png: $(PLAY_RUN)/done rskills/figures/fig1.py rskills/figures/scene.py | $(DEV)
	$(PY) -m rskills.figures fig1

$(FIGDIR)/policy.png: $(RUNS)/fig9/sweep/done rskills/figures/policy.py | $(DEV)
	$(PY) -m rskills.figures policy

fig1: $(FIGDIR)/fig1.png
policy: $(FIGDIR)/policy.png

# Opens the venv's viewer (at RERUN_ADDR); without a display, or with SAVE, writes a .rrd file instead: SAVE=1 the
# run's replay.rrd, SAVE=name.rrd into the run's directory, SAVE=dir/name.rrd there. TRIAL=N opens on recorded
# trial N's own timeline (its swing against the time since its throw).
replay: | $(DEV)
	@test -n "$(RUN)" || { echo "usage: make replay RUN=results/runs/<experiment>/<run> [SAVE=1|name.rrd|path/name.rrd] [RERUN_ADDR=host:port] [TRIAL=N]" >&2; exit 2; }
	$(PY) -m rskills.figures replay $(RUN) $(if $(SAVE),--save $(filter-out 1,$(SAVE))) --addr $(RERUN_ADDR) \
		$(if $(TRIAL),--trial $(TRIAL))

# Screenshots of three replays in Rerun's web viewer, in headless Chromium, into docs/img/ (the Fig. 9 run's twice:
# the whole run, and one trial on its own timeline); and the README's gallery thumbnails from the figures
# `make figures` wrote. Chromium is a system package (`sudo apt-get install -y chromium` on Debian): checked first,
# before any run, and named if it is missing.
IMG := docs/img
FIG9_JOB := $(RUNS)/fig9/sweep/experiment.state_source=launch,learner.lam=1.0,seed=0
chromium-check: | $(DEV)
	@$(PY) -m rskills.figures shots --check

replay-shots: chromium-check $(RUNS)/fig4/default/done $(RUNS)/fig11/default/done $(RUNS)/fig9/sweep/done | $(DEV)
	$(PY) -m rskills.figures shots $(RUNS)/fig4/default $(IMG)/replay-fig4.jpg --layout imitation
	$(PY) -m rskills.figures shots $(RUNS)/fig11/default $(IMG)/replay-fig11.jpg --layout tracking
	$(PY) -m rskills.figures shots $(FIG9_JOB) $(IMG)/replay-fig9.jpg
	$(PY) -m rskills.figures shots $(FIG9_JOB) $(IMG)/replay-fig9-trial.jpg --trial pick --layout trial

thumbnails: figures | $(DEV)
	$(PY) -m rskills.figures thumbnails $(FIGDIR) $(IMG)

bench: $(BENCH)
	$(PY) -m rskills.bench

# The launchers' own overhead on a 20-job sweep (2 workers; two rounds, each launcher in turn, so that a change of
# the machine's load falls on all of them): short jobs (~1 s) on joblib, Ray and submitit_local, long ones (5 epochs
# of 50 + 50 throws, ~10 s) on joblib and Ray; Ray's fixed start-up and shutdown alone; the cost of a Fig. 9 trial:
# results/bench/sweep.md (about 15 min on a quiet machine).
bench-sweep: $(RAY)
	$(PY) -m rskills.bench.sweep_bench --repeats 2 --sizes short,long

clean-results:
	rm -rf $(RUNS) $(FIGDIR)/*.png $(FIGDIR)/*.pdf results/bench/*.json results/bench/*.md
