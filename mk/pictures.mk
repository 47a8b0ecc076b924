# Pictures of runs for the README (committed under docs/img/).
.PHONY: pictures
pictures: all
	@mkdir -p docs/img
	$(BUILD)/mcplan-run --planner mcds --terrain gaps --terrain-seed 7 --seed 7 \
	  --duration 30 --svg docs/img/biped2d-mcds.svg
	$(BUILD)/mcplan-run --planner blind --terrain gaps --terrain-seed 7 --seed 7 \
	  --duration 30 --svg docs/img/biped2d-blind.svg
	@mkdir -p $(BUILD)/frames
	$(BUILD)/mcplan-run --domain cassie --planner mcds --horizon 4.5 --budget 30 \
	  --threads 2 --terrain-seed 1 --seed 1 --duration 20 --svg docs/img/cassie-mcds.svg \
	  --trace $(BUILD)/frames/cassie-run.csv
	$(BUILD)/mcplan-run --domain cassie --planner mcds --horizon 4.5 --budget 30 \
	  --threads 2 --terrain field --terrain-seed 1 --seed 1 --duration 30 \
	  --svg docs/img/cassie-field-mcds.svg
	@$(MAKE) --no-print-directory cassie-frames
