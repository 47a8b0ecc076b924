# Sweeps on a Slurm cluster (tools/slurm-*.sh; docs/experiments.md).
#   make slurm-check      a real single-node cluster on this machine (root):
#                         array sweep == local run, a cancelled shard
#                         resubmitted, the figures via Slurm (~1 min); also
#                         run by make test (tests/test_slurm.c)
#   make figures SLURM=1  the README's figures as job arrays (= make figures-slurm);
#                         SWEEP_PARTITION, SWEEP_ACCOUNT, SWEEP_TIME, SWEEP_CPUS,
#                         SWEEP_SETUP, SWEEP_SBATCH, SWEEP_WAIT, FIG_SHARDS,
#                         FIG5_SHARDS and the FIG_* settings pass through
.PHONY: slurm-check figures-slurm

SLURM_SWEEP_ENV = $(foreach v,$(filter SWEEP_%,$(.VARIABLES)),$(v)='$($(v))')

slurm-check: all
	BUILD=$(BUILD) bash tools/slurm-check.sh

figures-slurm: all
	$(FIGURES_ENV) $(SLURM_SWEEP_ENV) BUILD=$(BUILD) bash tools/slurm-figures.sh
