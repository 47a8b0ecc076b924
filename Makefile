# mcplan: one Makefile, out-of-tree objects under build/.
#   make            library and programs (build/)
#   make test       install missing packages, build, run every CMocka test
#   make check      the fast loop: core, planners, biped2d, the flags and the
#                   LCM unit tests over memq://, the fuzz corpora (no Java,
#                   Slurm, qemu, network namespaces or sweeps; < 1 min)
#   make demo       the main job (MCDS on a random gap terrain)
#   make bench      speed figures (ratios, rerunnable)
#   make SANITIZE=1 the same with AddressSanitizer + UBSan (build/sanitize/)
#   make install    PREFIX=/usr/local DESTDIR=
# Modules add their own rules in mk/*.mk (included below).

CC      ?= cc
, := ,
PREFIX  ?= /usr/local
VERSION := $(shell sed -n 's/^#define MCP_VERSION "\(.*\)"/\1/p' include/mcplan/version.h)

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
             -Iinclude -Isrc -I$(BUILD)/gen -MMD -MP
LDFLAGS ?=

# Four libraries, one per set of outside dependencies, so a program (and a
# user of the pkg-config files) links only what it uses:
#   libmcplan-core    src/core, src/planners, src/biped2d, src/runtime but
#                     the Cassie world: the C library and libm only (it
#                     cross-builds for embedded targets: mk/cross.mk)
#   libmcplan-cassie  src/cassie, the Cassie world and the list of every
#                     world a program hands to mcp_world_use
#                     (runtime/world_list.c): needs MuJoCo
#   libmcplan-lcm     src/lcm and the generated message types: needs LCM
#   libmcplan-frames  src/frames, offscreen frames: needs GLFW and zlib
CASSIE_SRC := $(wildcard src/cassie/*.c) src/runtime/world_cassie.c \
              src/runtime/world_list.c
LCM_SRC    := $(wildcard src/lcm/*.c)
FRAMES_SRC := $(wildcard src/frames/*.c)
CORE_SRC   := $(filter-out $(CASSIE_SRC) $(LCM_SRC) $(FRAMES_SRC) src/apps/%, \
                $(wildcard src/*/*.c))
LIB_SRC    := $(CORE_SRC) $(CASSIE_SRC) $(LCM_SRC) $(FRAMES_SRC)
APP_SRC  := $(wildcard src/apps/mcplan-*.c)
TEST_SRC := $(wildcard tests/test_*.c)
# Test support: what every test links, and the fixtures that need the
# Cassie or LCM library (linked only into the tests that link that library).
SUP_CASSIE_SRC := tests/support/cassie.c
SUP_LCM_SRC    := tests/support/lcm.c
SUP_SRC  := $(filter-out $(SUP_CASSIE_SRC) $(SUP_LCM_SRC),$(wildcard tests/support/*.c))
# Generated sources (lcm-gen) that go into libmcplan-lcm; mk/lcm.mk adds.
GEN_SRC  :=

obj = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))
LIB_CORE   := $(BUILD)/libmcplan-core.a
LIB_CASSIE := $(BUILD)/libmcplan-cassie.a
LIB_LCM    := $(BUILD)/libmcplan-lcm.a
LIB_FRAMES := $(BUILD)/libmcplan-frames.a
LIBS       := $(LIB_CORE) $(LIB_CASSIE) $(LIB_LCM) $(LIB_FRAMES)

include $(sort $(wildcard mk/*.mk))

LIB_OBJ  := $(call obj,$(LIB_SRC)) $(GEN_SRC:%.c=%.o)
APPS     := $(APP_SRC:src/apps/%.c=$(BUILD)/%)
# Built for development, not installed (it reads private headers).
NOINST_APPS := $(BUILD)/mcplan-cassie-walk $(BUILD)/mcplan-robot-agree
TESTS    := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
SUP_OBJ  := $(call obj,$(SUP_SRC))
SUP_CASSIE_OBJ := $(call obj,$(SUP_CASSIE_SRC))
SUP_LCM_OBJ    := $(call obj,$(SUP_LCM_SRC))
# Tests count allocations by wrapping the allocator (tests/support/alloc.c).
TEST_LDFLAGS := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free \
                -Wl,--wrap=aligned_alloc,--wrap=posix_memalign,--wrap=strdup,--wrap=strndup

.SECONDARY:
.PHONY: all test test-build check demo bench install uninstall clean deps format-check
.DEFAULT_GOAL := all

all: $(LIBS) $(APPS)

deps:
	@bash tools/install-deps.sh

$(BUILD)/obj/%.o: %.c | $(GEN_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

$(LIB_CORE): $(call obj,$(CORE_SRC))
$(LIB_CASSIE): $(call obj,$(CASSIE_SRC))
$(LIB_LCM): $(call obj,$(LCM_SRC)) $(GEN_SRC:%.c=%.o)
$(LIB_FRAMES): $(call obj,$(FRAMES_SRC))
$(LIBS):
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

# A link line from its prerequisites: objects, then our libraries highest
# layer first (list them so), then the outside libraries those need. (The
# worlds a program opens by name are the list it hands to mcp_world_use,
# not something the link line picks.)
SYSLIBS = $(if $(filter %-frames.a,$^),-lglfw -lz) $(if $(filter %-lcm.a,$^),-llcm) \
          $(if $(filter %-cassie.a,$^),-lmujoco) -lpthread -lm
LINK    = $(CC) $(SANFLAGS) $(LDFLAGS) $(filter %.o,$^) $(filter %.a,$^) \
          $(SYSLIBS) -o $@

# What each program links. A new program must be added to one list (make
# says "No rule" otherwise).
CASSIE_APPS := run experiment bench cassie-walk robot-agree dgen-train
LCM_APPS    := planner sim log-svg
$(CASSIE_APPS:%=$(BUILD)/mcplan-%): $(BUILD)/mcplan-%: $(BUILD)/obj/src/apps/mcplan-%.o \
                                    $(LIB_CASSIE) $(LIB_CORE)
	$(LINK)
$(LCM_APPS:%=$(BUILD)/mcplan-%): $(BUILD)/mcplan-%: $(BUILD)/obj/src/apps/mcplan-%.o \
                                 $(LIB_LCM) $(LIB_CASSIE) $(LIB_CORE)
	$(LINK)
$(BUILD)/mcplan-frames: $(BUILD)/obj/src/apps/mcplan-frames.o $(LIB_FRAMES) \
                        $(LIB_CASSIE) $(LIB_CORE)
	$(LINK)

# Tests link what they test: the core's tests link libmcplan-core alone, so
# that the core building without MuJoCo and LCM is checked on every build.
CASSIE_TESTS := $(filter $(BUILD)/tests/test_cassie_% $(BUILD)/tests/test_planner_threads \
                  $(BUILD)/tests/test_episode $(BUILD)/tests/test_world_terrain \
                  $(BUILD)/tests/test_held $(BUILD)/tests/test_hand_over,$(TESTS))
LCM_TESTS    := $(filter $(BUILD)/tests/test_lcm_% $(BUILD)/tests/test_noalloc \
                  $(BUILD)/tests/test_spy_plan,$(TESTS))
FRAMES_TESTS := $(filter $(BUILD)/tests/test_frames,$(TESTS))
# (mk/fuzz.mk links its replays, build/tests/fuzz/, itself.)
CORE_TESTS   := $(filter-out $(CASSIE_TESTS) $(LCM_TESTS) $(FRAMES_TESTS) \
                  $(BUILD)/tests/fuzz/%,$(TESTS))
TEST_LINK = $(CC) $(SANFLAGS) $(LDFLAGS) $(TEST_LDFLAGS) $(filter %.o,$^) \
            $(filter %.a,$^) -lcmocka $(SYSLIBS) -o $@
# What each test links besides its object and tests/support (in link
# order: a library before the ones it calls).
$(CORE_TESTS):   $(LIB_CORE)
$(CASSIE_TESTS): $(SUP_CASSIE_OBJ) $(LIB_CASSIE) $(LIB_CORE)
$(LCM_TESTS):    $(SUP_CASSIE_OBJ) $(SUP_LCM_OBJ) $(LIB_LCM) $(LIB_CASSIE) $(LIB_CORE)
$(FRAMES_TESTS): $(LIB_FRAMES) $(LIB_CASSIE) $(LIB_CORE)
$(CORE_TESTS) $(CASSIE_TESTS) $(LCM_TESTS) $(FRAMES_TESTS): $(BUILD)/tests/%: \
    $(BUILD)/obj/tests/%.o $(SUP_OBJ)
	@mkdir -p $(dir $@)
	$(TEST_LINK)

test-build: $(LIBS) $(APPS) $(TESTS)

# Packages first (a fresh machine has none), then build, then run.
test:
	@bash tools/install-deps.sh
	@$(MAKE) --no-print-directory test-build
	@BUILD=$(BUILD) bash tools/run-tests.sh $(TESTS)

# The edit-compile-test loop (46 s here): the unit tests that need no
# outside service or long run. Slurm, the LCM processes in network
# namespaces, lcm-spy (Java), the qemu cross builds, the install, frames,
# the experiment figures and the long episodes stay in make test, which is
# the whole suite and what CI runs.
CHECK_TESTS := $(filter $(addprefix $(BUILD)/tests/,test_rng test_planner_% test_biped2d_% \
                 test_terrain_file test_world_terrain test_opts test_cli_run test_cli_options test_view \
                 test_experiment test_lcm_msg test_lcm_node test_lcm_robot test_lcm_robot_node \
                 test_lcm_sim test_lcm_sim_errors test_spy_plan test_noalloc fuzz/%),$(TESTS))
check: $(LIBS) $(APPS) $(CHECK_TESTS)
	@BUILD=$(BUILD) bash tools/run-tests.sh $(CHECK_TESTS)

# The files that do not follow .clang-format (not in test or check: the
# tree is reformatted in one commit; see docs/maintaining.md).
format-check:
	@bash tools/format-check.sh

# The first command on a fresh machine: packages first, as for test.
demo:
	@bash tools/install-deps.sh
	@$(MAKE) --no-print-directory all
	$(BUILD)/mcplan-run $(DEMO_ARGS)

bench: all
	$(BUILD)/mcplan-bench

# pkg-config files, one per library (Requires pulls in the layers below),
# and mcplan.pc for the whole set but frames. They are written at install
# time for that PREFIX; nothing else depends on it (the programs find their
# models relative to themselves), so `make; make install PREFIX=...` works.
# The static libraries need their outside dependencies on every link line,
# so those go in Libs (not Libs.private).
PC_HEAD = prefix=$(PREFIX)\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n
PC_DESC = Real-time Monte-Carlo planner for legged robots (UCT, MCDS)
define pc_write
	printf '$(PC_HEAD)$(4)\nName: $(1)\nDescription: $(PC_DESC): $(2)\nVersion: $(VERSION)\n$(3)Cflags: -I$${includedir}\n' \
	  > $(BUILD)/pkgconfig/$(1).pc
endef
INSTALL_PC := mcplan-core mcplan-cassie mcplan-lcm mcplan-frames mcplan
install: all
	@mkdir -p $(BUILD)/pkgconfig
	$(call pc_write,mcplan-core,core planner and planar biped (no MuJoCo, no LCM),Libs: -L$${libdir} -lmcplan-core -lpthread -lm\n)
	$(call pc_write,mcplan-cassie,Cassie in MuJoCo and every world,Requires: mcplan-core\nLibs: -L$${libdir} -lmcplan-cassie -lmujoco\n,modeldir=$${prefix}/share/mcplan/models\n)
	$(call pc_write,mcplan-lcm,the LCM planner and world nodes,Requires: mcplan-core\nLibs: -L$${libdir} -lmcplan-lcm -llcm\n)
	$(call pc_write,mcplan-frames,offscreen MuJoCo frames of Cassie runs,Requires: mcplan-cassie\nLibs: -L$${libdir} -lmcplan-frames -lglfw -lz\n)
	$(call pc_write,mcplan,everything but frames (core$(,) Cassie$(,) LCM),Requires: mcplan-lcm mcplan-cassie\n)
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/mcplan \
	  $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/mcplan/models
	install -m 644 $(LIBS) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/mcplan/*.h $(DESTDIR)$(PREFIX)/include/mcplan/
	install -m 644 $(INSTALL_PC:%=$(BUILD)/pkgconfig/%.pc) $(DESTDIR)$(PREFIX)/lib/pkgconfig/
	install -m 755 $(filter-out $(NOINST_APPS),$(APPS)) $(DESTDIR)$(PREFIX)/bin/
	$(if $(wildcard models/*.*),install -m 644 $(wildcard models/*.*) $(DESTDIR)$(PREFIX)/share/mcplan/models/)
	$(if $(wildcard models/worlds/*),install -d $(DESTDIR)$(PREFIX)/share/mcplan/models/worlds && \
	  install -m 644 $(wildcard models/worlds/*) $(DESTDIR)$(PREFIX)/share/mcplan/models/worlds/)
	$(if $(wildcard models/menagerie/*),install -d $(DESTDIR)$(PREFIX)/share/mcplan/models/menagerie && \
	  install -m 644 $(wildcard models/menagerie/*) $(DESTDIR)$(PREFIX)/share/mcplan/models/menagerie/)

# Also removes what earlier versions installed (libmcplan.a).
uninstall:
	rm -rf $(DESTDIR)$(PREFIX)/include/mcplan $(DESTDIR)$(PREFIX)/share/mcplan
	rm -f $(addprefix $(DESTDIR)$(PREFIX)/lib/,$(notdir $(LIBS)) libmcplan.a)
	rm -f $(INSTALL_PC:%=$(DESTDIR)$(PREFIX)/lib/pkgconfig/%.pc)
	rm -f $(addprefix $(DESTDIR)$(PREFIX)/bin/,$(notdir $(APPS)))

clean:
	rm -rf build

DEMO_ARGS ?= --domain biped2d --planner mcds --terrain gaps --terrain-seed 7 \
             --seed 7 --duration 30 --svg $(BUILD)/demo.svg

-include $(LIB_OBJ:.o=.d) $(SUP_OBJ:.o=.d) $(SUP_CASSIE_OBJ:.o=.d) $(SUP_LCM_OBJ:.o=.d) $(TESTS:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.d) \
         $(APP_SRC:%.c=$(BUILD)/obj/%.d)
