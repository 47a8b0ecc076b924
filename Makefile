# mcplan: one Makefile, out-of-tree objects under build/.
#   make            library and programs (build/)
#   make test       install missing packages, build, run every CMocka test
#   make demo       the main job (MCDS on a random gap terrain)
#   make bench      speed figures (ratios, rerunnable)
#   make SANITIZE=1 the same with AddressSanitizer + UBSan (build/sanitize/)
#   make install    PREFIX=/usr/local DESTDIR=
# Modules add their own rules in mk/*.mk (included below).

CC      ?= cc
PREFIX  ?= /usr/local
VERSION := 0.1.0

ifeq ($(SANITIZE),1)
BUILD   ?= build/sanitize
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined \
            -fno-omit-frame-pointer
OPT     ?= -O1
else
BUILD   ?= build
SANFLAGS :=
OPT     ?= -O2
endif

WARN    := -Wall -Wextra -Wpedantic -Wvla -Werror -Wshadow -Wstrict-prototypes
CFLAGS  ?= $(OPT) -g
ALL_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L $(WARN) $(CFLAGS) $(SANFLAGS) \
             -Iinclude -Isrc -I$(BUILD)/gen -MMD -MP \
             -DMCPLAN_DATADIR=\"$(PREFIX)/share/mcplan\"
LDFLAGS ?=
LDLIBS  := -lmujoco -llcm -lpthread -lm

LIB_SRC  := $(filter-out src/apps/%,$(wildcard src/*/*.c))
APP_SRC  := $(wildcard src/apps/mcplan-*.c)
TEST_SRC := $(wildcard tests/test_*.c)
SUP_SRC  := $(wildcard tests/support/*.c)
# Generated sources (lcm-gen) that go into the library; mk/ fragments add.
GEN_SRC  :=

include $(sort $(wildcard mk/*.mk))

LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/obj/%.o) $(GEN_SRC:%.c=%.o)
APPS     := $(APP_SRC:src/apps/%.c=$(BUILD)/%)
TESTS    := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
SUP_OBJ  := $(SUP_SRC:%.c=$(BUILD)/obj/%.o)
LIB      := $(BUILD)/libmcplan.a
# Tests count allocations by wrapping the allocator (tests/support/alloc.c).
TEST_LDFLAGS := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free \
                -Wl,--wrap=aligned_alloc,--wrap=posix_memalign,--wrap=strdup,--wrap=strndup

.SECONDARY:
.PHONY: all test test-build demo bench install uninstall clean deps
.DEFAULT_GOAL := all

all: $(LIB) $(APPS)

deps:
	@bash tools/install-deps.sh

$(BUILD)/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(BUILD)/mcplan-%: $(BUILD)/obj/src/apps/mcplan-%.o $(LIB)
	$(CC) $(SANFLAGS) $(LDFLAGS) $< $(LIB) $(LDLIBS) -o $@

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(SUP_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(SANFLAGS) $(LDFLAGS) $(TEST_LDFLAGS) $< $(SUP_OBJ) $(LIB) \
	  -lcmocka $(LDLIBS) -o $@

test-build: $(LIB) $(APPS) $(TESTS)

# Packages first (a fresh machine has none), then build, then run.
test:
	@bash tools/install-deps.sh
	@$(MAKE) --no-print-directory test-build
	@BUILD=$(BUILD) bash tools/run-tests.sh $(TESTS)

demo: all
	$(BUILD)/mcplan-run $(DEMO_ARGS)

bench: all
	$(BUILD)/mcplan-bench

# The static library needs its dependencies on every link line, so they go
# in Libs (not Libs.private).
install: all
	@mkdir -p $(BUILD)
	printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: mcplan\nDescription: Real-time Monte-Carlo planner for legged robots (UCT, MCDS)\nVersion: %s\nLibs: -L$${libdir} -lmcplan -lmujoco -llcm -lpthread -lm\nCflags: -I$${includedir}\n' \
	  '$(PREFIX)' '$(VERSION)' > $(BUILD)/mcplan.pc
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/mcplan \
	  $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/mcplan/models
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/mcplan/*.h $(DESTDIR)$(PREFIX)/include/mcplan/
	install -m 644 $(BUILD)/mcplan.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/
	install -m 755 $(APPS) $(DESTDIR)$(PREFIX)/bin/
	$(if $(wildcard models/*),install -m 644 $(wildcard models/*) $(DESTDIR)$(PREFIX)/share/mcplan/models/)

uninstall:
	rm -rf $(DESTDIR)$(PREFIX)/include/mcplan $(DESTDIR)$(PREFIX)/share/mcplan
	rm -f $(DESTDIR)$(PREFIX)/lib/libmcplan.a $(DESTDIR)$(PREFIX)/lib/pkgconfig/mcplan.pc
	rm -f $(addprefix $(DESTDIR)$(PREFIX)/bin/,$(notdir $(APPS)))

clean:
	rm -rf build

DEMO_ARGS ?= --domain biped2d --planner mcds --terrain gaps --terrain-seed 7 \
             --seed 7 --duration 30 --svg $(BUILD)/demo.svg

-include $(LIB_OBJ:.o=.d) $(SUP_OBJ:.o=.d) $(TESTS:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.d) \
         $(APP_SRC:%.c=$(BUILD)/obj/%.d)
