# Deterministic instruction counts of planning cycles (valgrind callgrind).
.PHONY: callgrind
callgrind: all
	@bash tools/callgrind.sh $(BUILD) 5
