# Frames of a Cassie run rendered offscreen by MuJoCo (tools/cassie-frames.c,
# tools/frames/; not installed, not in the library). They need an OpenGL
# context: GLFW on an X display, here a private Xvfb from xvfb-run.
#   make cassie-frames   the README's contact sheet, docs/img/cassie-frames.png:
#                        the planned run of `make pictures`' Cassie SVG (20 s,
#                        MCDS, horizon 4.5, budget 30, seeds 1), traced, then
#                        replayed and rendered
FRAMES_SRC := $(wildcard tools/frames/*.c)
FRAMES_OBJ := $(FRAMES_SRC:%.c=$(BUILD)/obj/%.o)
FRAMES_LIBS := -lglfw -lz
FRAMES_SUP := $(patsubst %.c,$(BUILD)/obj/%.o,$(wildcard tests/support/*.c))
FRAMES_RUN := --domain cassie --planner mcds --horizon 4.5 --budget 30 \
              --threads 2 --terrain-seed 1 --seed 1 --duration 20

$(BUILD)/cassie-frames: $(BUILD)/obj/tools/cassie-frames.o $(FRAMES_OBJ) $(BUILD)/libmcplan.a
	$(CC) $(SANFLAGS) $(LDFLAGS) $^ $(FRAMES_LIBS) $(LDLIBS) -o $@

# The test links the frames objects and GLFW besides the usual test set.
$(BUILD)/tests/test_frames: $(BUILD)/obj/tests/test_frames.o $(FRAMES_OBJ) \
                            $(FRAMES_SUP) $(BUILD)/libmcplan.a
	@mkdir -p $(dir $@)
	$(CC) $(SANFLAGS) $(LDFLAGS) $(TEST_LDFLAGS) $(filter %.o,$^) \
	  $(BUILD)/libmcplan.a -lcmocka $(FRAMES_LIBS) $(LDLIBS) -o $@
$(BUILD)/obj/tests/test_frames.o: ALL_CFLAGS += -Itools

# The planned run is traced once (about a minute of CPU); the sheet is
# redrawn from the trace whenever the renderer changes.
$(BUILD)/frames/cassie-run.csv: $(BUILD)/mcplan-run
	@mkdir -p $(dir $@)
	$(BUILD)/mcplan-run $(FRAMES_RUN) --trace $@.tmp
	mv $@.tmp $@

.PHONY: cassie-frames
cassie-frames: $(BUILD)/cassie-frames $(BUILD)/frames/cassie-run.csv
	@mkdir -p docs/img
	xvfb-run -a -s '-screen 0 1024x768x24' $(BUILD)/cassie-frames $(FRAMES_RUN) \
	  --replay $(BUILD)/frames/cassie-run.csv --out docs/img/cassie-frames.png

test-build: $(BUILD)/cassie-frames
-include $(BUILD)/obj/tools/cassie-frames.d $(FRAMES_OBJ:%.o=%.d)
