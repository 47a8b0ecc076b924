# Planners: allocation in src/core and src/planners must fail to compile.
# Every .c there includes core/noalloc.h last (it poisons malloc & co.),
# and a probe that calls malloc after it must be rejected by the compiler.
NOALLOC_SRC := $(wildcard src/core/*.c src/planners/*.c)

.PHONY: noalloc-check
noalloc-check:
	@bad=""; for f in $(NOALLOC_SRC); do \
	  last=$$(grep '^#include' $$f | tail -n 1); \
	  [ "$$last" = '#include "core/noalloc.h"' ] || bad="$$bad $$f"; \
	done; \
	if [ -n "$$bad" ]; then echo "noalloc-check: core/noalloc.h not the last include in:$$bad"; exit 1; fi
	@if printf '#include <stdlib.h>\n#include "core/noalloc.h"\nvoid *f(void);\nvoid *f(void) { return malloc(1); }\n' | \
	  $(CC) -std=c11 -Iinclude -Isrc -fsyntax-only -x c - 2>/dev/null; then \
	  echo "noalloc-check: malloc compiled after core/noalloc.h"; exit 1; fi

test-build: noalloc-check

# Where UCT's gap to MCDS under noise lies (beyond the paper;
# tools/uct-noise-why.sh): traces of 40 committed noise trials per planner
# (switch rates, plan shapes) and UCT's exploration constant. About 15 CPU min.
.PHONY: uct-noise-why
uct-noise-why: all
	@BUILD=$(BUILD) bash tools/uct-noise-why.sh

# Figure 3's two panels with the planners beyond the paper beside the paper's
# (tools/robust-figure.sh): runs what is missing, then draws
# docs/figures/robust-fig3{,-det}.{png,svg}.
.PHONY: robust-figure
robust-figure: all
	@BUILD=$(BUILD) bash tools/robust-figure.sh
