# Cassie development tool (built, not installed): build/mcplan-cassie-walk
# (src/apps/mcplan-cassie-walk.c; linked by the Makefile's CASSIE_APPS).

# Instructions per simulated second of Cassie walking (callgrind, inside
# cas_advance), on the full model (the world's) and on the planning models
# (models/cassie-plan.xml, rigid legs; models/cassie-plan-soft.xml, the
# springs kept; docs/cassie-weave.md section 5; the plan bound holds both):
#   make callgrind-cassie [CALLGRIND_BOUND=N] [CALLGRIND_PLAN_BOUND=N]
.PHONY: callgrind-cassie
callgrind-cassie: $(BUILD)/mcplan-cassie-walk
	@bash tools/callgrind.sh $(BUILD) 6 cassie-walk $(CALLGRIND_BOUND)
	@bash tools/weave-callgrind.sh $(BUILD) 6 models/cassie-plan.xml $(CALLGRIND_PLAN_BOUND)
	@bash tools/weave-callgrind.sh $(BUILD) 6 models/cassie-plan-soft.xml $(CALLGRIND_PLAN_BOUND)

# How well the planning models predict the full one: the next 0.3 s cycle
# from 300 states sampled from random walking, models/cassie-plan.xml then
# models/cassie-plan-soft.xml, then the next 15 cycles (a 4.5 s plan) of
# each (docs/figures/cassie-plan-error.txt).
.PHONY: cassie-plan-error
cassie-plan-error: $(BUILD)/mcplan-cassie-walk
	@{ for k in 1 15; do for m in models/cassie-plan.xml models/cassie-plan-soft.xml; do \
	     CAS_CYCLES=$$k CAS_PLAN_MODEL=$$m $(BUILD)/mcplan-cassie-walk model-error || exit 1; \
	   done; done; } | tee docs/figures/cassie-plan-error.txt

# How hard the field is: each action held for 30 s on 100 field layouts,
# failed by the field's rule (fell, touched a box or under half the goal distance)
# (Wilson 95 % intervals); rows in docs/figures/cassie-field-held.csv.
.PHONY: cassie-field-held
cassie-field-held: $(BUILD)/mcplan-cassie-walk
	@$(BUILD)/mcplan-cassie-walk field-held 30 > $(BUILD)/cassie-field-held.txt
	@sed -n 's/^csv://p' $(BUILD)/cassie-field-held.txt > docs/figures/cassie-field-held.csv
	@grep -v '^csv:' $(BUILD)/cassie-field-held.txt

# Cassie on the field in real time over LCM (world and planner as two
# processes, 60 s, the paper's 30 s budget): the recording, the path, each
# cycle's wall time against the deadline (tools/cassie-realtime.sh; RT_*
# variables). Wall time: run it on a quiet machine and say the load.
.PHONY: cassie-realtime
cassie-realtime: all
	@BUILD=$(BUILD) bash tools/cassie-realtime.sh

# Why UCT and MCDS come out level on the field (tools/cassie-field-why.sh):
# a budget sweep at the 4.5 s horizon on Figure 5's terrains, and per-cycle
# traces (rollouts, action switches). WHY_* variables; about 40 CPU min.
.PHONY: cassie-field-why
cassie-field-why: all
	@BUILD=$(BUILD) bash tools/cassie-field-why.sh

# How hard the weave course is (tools/weave-held.sh): each action held for
# 30 s and the blind walker on 100 weave layouts, and each layout's route
# replayed in MuJoCo; rows in docs/figures/weave-{held,blind,routes}.csv.
.PHONY: weave-held
weave-held: $(BUILD)/mcplan-cassie-walk $(BUILD)/mcplan-run
	@bash tools/weave-held.sh $(BUILD)

# Cassie's action primitives measured on models/cassie.xml
# (tools/weave-primitives.sh): docs/figures/cassie-primitives.csv and the
# start's walk in src/cassie/weave.c.
.PHONY: weave-primitives
weave-primitives: $(BUILD)/mcplan-cassie-walk
	@bash tools/weave-primitives.sh $(BUILD)

# Figure 5 on the weave course (tools/figure5.sh with FIG5_TERRAIN=weave):
# horizons 1.5..7.5 s, the 30 s budget, blind, UCT, MCDS and predictive
# sampling, then MCDS with --preset robot (a fifth panel, run after the
# others), 100 trials a point from seed 1001 (held out: no layout of
# those seeds was looked at while the course was made). Resumable (rerun
# to carry on); the results file and the figure in docs/figures/weave-fig5/.
# Any FIG_* / FIG5_* variable overrides these. Hours of CPU: run at nice 19.
.PHONY: figure5-weave
figure5-weave: all
	@FIG_OUT=docs/figures/weave-fig5 FIG5_TERRAIN=weave FIG5_TRIALS=100 FIG_SEED=1001 \
	  FIG5_PLANNERS=blind,uct,mcds,sampling,robot $(FIGURES_ENV) BUILD=$(BUILD) nice -n 19 bash tools/figure5.sh
