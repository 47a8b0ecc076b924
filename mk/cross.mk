# Embedded targets: the core library (libmcplan-core's sources: neither
# MuJoCo nor LCM) and a planning episode on it (tests/cross/episode.c),
# cross-built for aarch64 and armhf with Debian's cross compilers, and once
# natively with the same flags as the reference; tests/test_cross.c runs
# the cross builds under qemu-user and compares. Built once at -O2 under
# build/cross/ whatever BUILD is (a SANITIZE=1 run reuses them), linked
# static so qemu needs no target root.
#   make cross    just these builds
CROSS_DIR    := build/cross
CROSS_ARCHS  := native aarch64 armhf
CROSS_CC_native  := $(CC)
CROSS_CC_aarch64 := aarch64-linux-gnu-gcc
CROSS_CC_armhf   := arm-linux-gnueabihf-gcc
CROSS_CFLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L $(WARN) -O2 -Iinclude -Isrc -MMD -MP
CROSS_SRC    := $(CORE_SRC) tests/cross/episode.c
CROSS_BINS   := $(CROSS_ARCHS:%=$(CROSS_DIR)/%/episode)

define cross_arch
$(CROSS_DIR)/$(1)/obj/%.o: %.c
	@mkdir -p $$(dir $$@)
	$$(CROSS_CC_$(1)) $$(CROSS_CFLAGS) -c $$< -o $$@
$(CROSS_DIR)/$(1)/episode: $$(CROSS_SRC:%.c=$(CROSS_DIR)/$(1)/obj/%.o)
	$$(CROSS_CC_$(1)) -static $$^ -lpthread -lm -o $$@
-include $$(CROSS_SRC:%.c=$(CROSS_DIR)/$(1)/obj/%.d)
endef
$(foreach a,$(CROSS_ARCHS),$(eval $(call cross_arch,$(a))))

.PHONY: cross
cross: $(CROSS_BINS)
test-build: $(CROSS_BINS)
$(BUILD)/tests/test_cross: | $(CROSS_BINS)
