# Fuzzing (tests/fuzz/): coverage-guided targets for every parser of
# outside input (LCM messages, the results CSV, the flags).
#   make fuzz FUZZ_SECONDS=N   each target N s under libFuzzer with ASan and
#                              UBSan (clang, libclang-rt-14-dev); new inputs
#                              go to build/fuzz/corpus/<target>/, findings
#                              to build/fuzz/crash-* and stop the run
#   make fuzz-merge            fold what build/fuzz/corpus found into the
#                              committed corpus, minimized (libFuzzer -merge)
#   make test                  replays tests/fuzz/corpus/<target>/ through
#                              every target (build/tests/fuzz/fuzz_<target>, any
#                              compiler, SANITIZE=1 too)
# A new target is a new tests/fuzz/fuzz_<name>.c plus seeds in
# tests/fuzz/corpus/<name>/: nothing here names one.

FUZZ_SRC     := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_NAMES   := $(FUZZ_SRC:tests/fuzz/fuzz_%.c=%)
FUZZ_SECONDS ?= 60
FUZZ_CC      ?= clang
FUZZ_DIR     := build/fuzz
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=undefined \
                -fno-omit-frame-pointer
FUZZ_CFLAGS  := -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 $(WARN) -Wno-unused-command-line-argument \
                -Iinclude -Isrc -I$(BUILD)/gen -Itests/fuzz $(FUZZ_SAN) -fsanitize=fuzzer-no-link \
                -DMCPLAN_DATADIR=\"$(PREFIX)/share/mcplan\"

# (The Makefile's SYSLIBS and LINK pick the outside libraries from
# the prerequisites.)
# Replays: ordinary test binaries, one per target, built and run by make test.
FUZZ_REPLAYS := $(FUZZ_NAMES:%=$(BUILD)/tests/fuzz/fuzz_%)
TEST_SRC     += $(FUZZ_SRC)
$(BUILD)/obj/tests/fuzz/replay_%.o: tests/fuzz/replay.c | $(BUILD)/gen/.c.stamp
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/fuzz -DFUZZ_TARGET=\"$*\" -c $< -o $@
$(BUILD)/tests/fuzz/fuzz_%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(BUILD)/obj/tests/fuzz/replay_%.o \
                            $(LIB_LCM) $(LIB_CASSIE) $(LIB_CORE)
	@mkdir -p $(dir $@)
	$(CC) $(SANFLAGS) $(LDFLAGS) $(filter %.o,$^) $(filter %.a,$^) -lcmocka $(SYSLIBS) -o $@
test-build: $(FUZZ_REPLAYS)

# libFuzzer builds: the libraries but frames again, with clang and
# coverage, in one archive.
FUZZ_LIB_SRC := $(filter-out $(FRAMES_SRC),$(LIB_SRC))
FUZZ_LIB_OBJ := $(FUZZ_LIB_SRC:%.c=$(FUZZ_DIR)/obj/%.o) \
                $(patsubst lcm_types/%.lcm,$(FUZZ_DIR)/obj/gen/mcplan_%.o,$(wildcard lcm_types/*.lcm))
# (mk/lcm.mk comes after this file, so its GEN_SRC is not known yet.)
FUZZ_BINS    := $(FUZZ_NAMES:%=$(FUZZ_DIR)/fuzz_%)
$(FUZZ_DIR)/obj/%.o: %.c | $(BUILD)/gen/.c.stamp
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -MMD -MP -c $< -o $@
$(FUZZ_DIR)/obj/gen/%.o: $(BUILD)/gen/%.c $(BUILD)/gen/.c.stamp
	@mkdir -p $(dir $@)
	$(FUZZ_CC) -std=gnu11 -g -O1 $(FUZZ_SAN) -fsanitize=fuzzer-no-link -I$(BUILD)/gen -c $< -o $@
$(FUZZ_DIR)/libmcplan.a: $(FUZZ_LIB_OBJ)
	rm -f $@
	ar rcs $@ $^
$(FUZZ_DIR)/fuzz_%: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_%.o $(FUZZ_DIR)/libmcplan.a
	$(FUZZ_CC) $(FUZZ_SAN) -fsanitize=fuzzer $^ -llcm -lmujoco -lpthread -lm -o $@

# The seeds: valid messages, rows and flags, written by a small program
# (run once; its output is committed with the corpus).
$(BUILD)/fuzz-seeds: $(BUILD)/obj/tests/fuzz/seeds.o $(LIB_LCM) $(LIB_CASSIE) $(LIB_CORE)
	$(LINK)

.PHONY: fuzz fuzz-build fuzz-merge fuzz-seeds
fuzz-build: $(FUZZ_BINS)
fuzz-seeds: $(BUILD)/fuzz-seeds
	$(BUILD)/fuzz-seeds tests/fuzz/corpus
# Each target from the committed corpus, new finds kept in build/fuzz.
fuzz: fuzz-build
	@bash tools/fuzz.sh run $(FUZZ_SECONDS) $(FUZZ_NAMES)
fuzz-merge: fuzz-build
	@bash tools/fuzz.sh merge 0 $(FUZZ_NAMES)

-include $(FUZZ_LIB_OBJ:.o=.d) $(FUZZ_SRC:tests/fuzz/%.c=$(FUZZ_DIR)/obj/tests/fuzz/%.d) \
         $(BUILD)/obj/tests/fuzz/seeds.d

# The live fuzzer (tools/lcm-test.sh fuzz): mutated messages and the corpus
# above published on every channel at running processes.
$(BUILD)/lcm-fuzz: $(BUILD)/obj/tests/fuzz/lcm_live.o $(LIB_LCM) $(LIB_CASSIE) $(LIB_CORE)
	$(LINK)
all test-build: $(BUILD)/lcm-fuzz
-include $(BUILD)/obj/tests/fuzz/lcm_live.d
