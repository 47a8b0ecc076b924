# Frames of a Cassie run rendered offscreen by MuJoCo (src/frames/, in
# libmcplan-frames; the program src/apps/mcplan-frames.c). They need an
# OpenGL context: GLFW on an X display, here a private Xvfb from xvfb-run.
#   make cassie-frames   the README's contact sheet, docs/img/cassie-frames.png:
#                        the planned run of `make pictures`' Cassie SVG (20 s,
#                        MCDS, horizon 4.5, budget 30, seeds 1), traced, then
#                        replayed and rendered
FRAMES_RUN := --domain cassie --planner mcds --horizon 4.5 --budget 30 \
              --threads 2 --terrain-seed 1 --seed 1 --duration 20

# The planned run is traced once (about a minute of CPU); the sheet is
# redrawn from the trace whenever the renderer changes.
$(BUILD)/frames/cassie-run.csv: $(BUILD)/mcplan-run
	@mkdir -p $(dir $@)
	$(BUILD)/mcplan-run $(FRAMES_RUN) --trace $@.tmp
	mv $@.tmp $@

.PHONY: cassie-frames
cassie-frames: $(BUILD)/mcplan-frames $(BUILD)/frames/cassie-run.csv
	@mkdir -p docs/img
	xvfb-run -a -s '-screen 0 1024x768x24' $(BUILD)/mcplan-frames $(FRAMES_RUN) \
	  --replay $(BUILD)/frames/cassie-run.csv --out docs/img/cassie-frames.png

# The world on a model no one here wrote (docs/cassie-world-model.md):
# MCDS planning on models/cassie.xml while the world simulates Menagerie's
# Cassie (its collision-only copy, models/menagerie/), 20 s of the course,
# traced, then replayed on Menagerie's model and rendered (its capsules:
# the copy has no meshes), and the run's path as an SVG.
#   make menagerie-frames   docs/img/menagerie-frames.png, menagerie-mcds.svg
MENAGERIE_RUN := --domain cassie --planner mcds --horizon 4.5 --budget 30 --threads 2 \
                 --terrain-seed 1 --seed 1 --duration 20
MENAGERIE_MJCF := models/menagerie/cassie.xml
$(BUILD)/frames/menagerie-run.csv: $(BUILD)/mcplan-run
	@mkdir -p $(dir $@) docs/img
	$(BUILD)/mcplan-run $(MENAGERIE_RUN) --world-model $(MENAGERIE_MJCF) --trace $@.tmp \
	  --svg docs/img/menagerie-mcds.svg
	mv $@.tmp $@

.PHONY: menagerie-frames
menagerie-frames: $(BUILD)/mcplan-frames $(BUILD)/frames/menagerie-run.csv
	xvfb-run -a -s '-screen 0 1024x768x24' $(BUILD)/mcplan-frames $(MENAGERIE_RUN) \
	  --model $(MENAGERIE_MJCF) --replay $(BUILD)/frames/menagerie-run.csv \
	  --out docs/img/menagerie-frames.png
