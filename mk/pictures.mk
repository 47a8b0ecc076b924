# Pictures of runs for the README (committed under docs/img/).
.PHONY: pictures
pictures: all
	@mkdir -p docs/img
	$(BUILD)/mcplan-run --planner mcds --terrain gaps --terrain-seed 7 --seed 7 \
	  --duration 30 --svg docs/img/biped2d-mcds.svg
	$(BUILD)/mcplan-run --planner blind --terrain gaps --terrain-seed 7 --seed 7 \
	  --duration 30 --svg docs/img/biped2d-blind.svg
