# Cassie development tool (not installed): build/cassie-walk
$(BUILD)/cassie-walk: $(BUILD)/obj/tools/cassie-walk.o $(BUILD)/libmcplan.a
	$(CC) $(SANFLAGS) $(LDFLAGS) $^ $(LDLIBS) -o $@

# Instructions per simulated second of Cassie walking (callgrind, inside
# cas_advance): make callgrind-cassie [CALLGRIND_BOUND=N]
.PHONY: callgrind-cassie
callgrind-cassie: $(BUILD)/cassie-walk
	@bash tools/callgrind.sh $(BUILD) 6 cassie-walk $(CALLGRIND_BOUND)
