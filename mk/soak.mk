# An hour of walking (docs/faults.md, "Soak"; not part of make test): the
# planar biped over LCM in real time for SOAK_MINUTES, the planner killed
# and restarted every 5 min, a 1 min CPU hog on every core every 15 min, 5 %
# message loss on both sides; then Cassie for SOAK_CASSIE_MINUTES. Memory,
# file descriptors, cycles and misses into docs/figures/soak-*.csv, the
# picture (RSS and cycle time against time) into docs/figures/soak-*.png.
#   make soak [SOAK_MINUTES=60] [SOAK_CASSIE_MINUTES=15] [SOAK_PARTS="biped cassie"]
SOAK_MINUTES ?= 60
SOAK_CASSIE_MINUTES ?= 15
SOAK_PARTS ?= biped cassie
.PHONY: soak
soak: all
	SOAK_MINUTES=$(SOAK_MINUTES) SOAK_CASSIE_MINUTES=$(SOAK_CASSIE_MINUTES) \
	  bash tools/soak.sh $(BUILD) $(SOAK_PARTS)
