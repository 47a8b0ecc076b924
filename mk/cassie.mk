# Cassie development tool (not installed): build/cassie-walk
$(BUILD)/cassie-walk: $(BUILD)/obj/tools/cassie-walk.o $(BUILD)/libmcplan.a
	$(CC) $(SANFLAGS) $(LDFLAGS) $^ $(LDLIBS) -o $@
