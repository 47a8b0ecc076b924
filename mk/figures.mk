# The paper's planar figures (tools/figures.sh; docs/experiments.md).
#   make figures         200 trials a point: hours (resumable: rerun to carry on)
#   make figures-quick   the same pipeline, 4 trials a point: a few minutes
# FIG_* variables (FIG_TRIALS, FIG_NOISE, FIG_JOBS, ...) pass through.
.PHONY: figures figures-quick

FIGURES_ENV = $(foreach v,$(filter FIG_%,$(.VARIABLES)),$(v)='$($(v))')

figures: all
	$(FIGURES_ENV) BUILD=$(BUILD) bash tools/figures.sh

figures-quick: all
	FIG_OUT=$(BUILD)/figures-quick FIG_TRIALS=4 $(FIGURES_ENV) BUILD=$(BUILD) bash tools/figures.sh
