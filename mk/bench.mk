# Deterministic instruction counts of planning cycles (valgrind callgrind).
#   make callgrind CALLGRIND_BOUND=5e6   fails above that many per simulated s
.PHONY: callgrind
callgrind: all
	@bash tools/callgrind.sh $(BUILD) 5 biped2d $(CALLGRIND_BOUND)
