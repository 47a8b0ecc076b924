# The paper's figures (tools/figures.sh, tools/figure5.sh; docs/experiments.md).
#   make figures         planar Figures 3 and 4 (200 trials a point) and the
#                        Cassie Figure 5 (50 a point): hours, resumable
#                        (rerun to carry on)
#   make figures-planar  only Figures 3 and 4
#   make figures-cassie  only Figure 5
#   make figures-quick   the same pipelines at a few trials: a few minutes
# FIG_* and FIG5_* variables (FIG_TRIALS, FIG_NOISE, FIG_JOBS, FIG5_TRIALS,
# ...) pass through.
.PHONY: figures figures-planar figures-cassie figures-quick

FIGURES_ENV = $(foreach v,$(filter FIG_% FIG5_%,$(.VARIABLES)),$(v)='$($(v))')

# SLURM=1: the same sweeps as Slurm job arrays (mk/slurm.mk).
ifeq ($(SLURM),1)
figures: figures-slurm
else
figures: figures-planar figures-cassie
endif

figures-planar: all
	$(FIGURES_ENV) BUILD=$(BUILD) bash tools/figures.sh

figures-cassie: all
	$(FIGURES_ENV) BUILD=$(BUILD) bash tools/figure5.sh

figures-quick: all
	FIG_OUT=$(BUILD)/figures-quick FIG_TRIALS=4 $(FIGURES_ENV) BUILD=$(BUILD) bash tools/figures.sh
	FIG_OUT=$(BUILD)/figures-quick FIG5_TRIALS=2 FIG5_DURATION=3 FIG5_HORIZONS=1.5,4.5 \
	  $(FIGURES_ENV) BUILD=$(BUILD) bash tools/figure5.sh

# The imperfect model (docs/results/imperfect.md): the held-out sweeps
# (resumable; IMPERFECT_TRIALS, IMPERFECT_JOBS, IMPERFECT_ONLY pass
# through), the mechanism (TRIALS runs a case) and the figure.
.PHONY: imperfect imperfect-why imperfect-figure
imperfect: all
	IMPERFECT_TRIALS=$(IMPERFECT_TRIALS) IMPERFECT_JOBS=$(IMPERFECT_JOBS) \
	  IMPERFECT_ONLY=$(IMPERFECT_ONLY) bash tools/imperfect-sweep.sh $(BUILD)
	bash tools/imperfect-figure.sh
imperfect-why: all
	bash tools/imperfect-why.sh $(BUILD)
imperfect-figure:
	bash tools/imperfect-figure.sh
