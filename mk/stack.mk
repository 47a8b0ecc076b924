# Worst-case stack of a planning cycle (fixed memory includes the stack):
# every .c in src/core and src/planners compiled with gcc's stack usage
# and call graph, once as the library is (the bound of the real build) and
# once at -O0 (every call of the source kept, so a recursion the
# optimiser turned into a loop still fails). tools/stack-bound.py fails
# on recursion, unbounded frames or an unresolved call through a pointer,
# and prints the bounds.
#   make stack
STACK_SRC := $(wildcard src/core/*.c src/planners/*.c)
STACK_DIR := $(BUILD)/stack

.PHONY: stack
stack:
	@rm -rf $(STACK_DIR) && mkdir -p $(STACK_DIR)/build $(STACK_DIR)/O0
	@for f in $(STACK_SRC); do \
	  o=$$(echo $$f | tr / _ | sed 's/\.c$$//'); \
	  $(CC) $(ALL_CFLAGS) -fstack-usage -fcallgraph-info=su -c $$f \
	    -o $(STACK_DIR)/build/$$o.o -MF $(STACK_DIR)/build/$$o.d || exit 1; \
	  $(CC) $(ALL_CFLAGS) -O0 -fstack-usage -fcallgraph-info=su -c $$f \
	    -o $(STACK_DIR)/O0/$$o.o -MF $(STACK_DIR)/O0/$$o.d || exit 1; \
	done
	@echo "stack: as built ($(OPT) $(SANFLAGS)):"
	@python3 tools/stack-bound.py $(STACK_DIR)/build
	@echo "stack: at -O0 (the source's call graph):"
	@python3 tools/stack-bound.py $(STACK_DIR)/O0

test-build: stack
