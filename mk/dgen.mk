# The learned discrepancy generator's model (beyond the paper, docs/planners.md):
#   make dgen-model   log MCDS searches on training terrains and fit the
#                     logistic regression into models/dgen-learned.txt
# Training terrains are gap seeds 10001..10040 (seed = terrain seed): the
# evaluation's terrain seeds are hashed from mcplan-experiment's base seed
# and the tests use small seeds (1..20), so none of them is trained on.
DGEN_TRAIN_FLAGS ?= --first-seed 10001 --terrains 40 --budget 3,10,30 --duration 30
.PHONY: dgen-model
dgen-model: $(BUILD)/mcplan-dgen-train
	$(BUILD)/mcplan-dgen-train --out models/dgen-learned.txt $(DGEN_TRAIN_FLAGS)

# The "Beyond the paper" figure (README.md) from docs/figures/beyond-fig4.csv.
.PHONY: beyond-figure
beyond-figure: all
	BUILD=$(BUILD) bash tools/beyond.sh docs/figures/beyond-fig4.csv docs/figures
