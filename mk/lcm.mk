# LCM message types: lcm_types/*.lcm -> C (into the library), Java (a types
# jar for lcm-spy). Generated files live under $(BUILD)/gen and are never
# committed.
#   make spy        lcm-spy with our types (needs a display)
#   make lcm-demo   world and planner in a private network namespace, 30 s
#   make lcm-jar    just the Java types jar

LCM_TYPES := $(sort $(wildcard lcm_types/*.lcm))
LCM_NAMES := $(LCM_TYPES:lcm_types/%.lcm=mcplan_%)
GEN_SRC   += $(LCM_NAMES:%=$(BUILD)/gen/%.c)
GEN_HDR   += $(LCM_NAMES:%=$(BUILD)/gen/%.h)
LCM_JAR   := $(BUILD)/gen/mcplan_lcmtypes.jar

# One lcm-gen run writes every type: a grouped target (GNU make 4.3), so
# make runs it once and knows it made every file. The outputs are touched
# because lcm-gen may leave an unchanged file's time alone, and a file
# older than its .lcm would be remade (and everything including it
# recompiled) on every make.
$(GEN_SRC) $(GEN_HDR) &: $(LCM_TYPES)
	@mkdir -p $(BUILD)/gen
	lcm-gen --c --c-no-pubsub --c-cpath $(BUILD)/gen --c-hpath $(BUILD)/gen $(LCM_TYPES)
	@touch $(GEN_SRC) $(GEN_HDR)
# A stamp newer than every generated file, for rules read before this file
# (mk/fuzz.mk), to which GEN_HDR is still empty.
$(BUILD)/gen/.c.stamp: $(GEN_SRC) $(GEN_HDR)
	@touch $@

# lcm-gen's C is not -Wpedantic clean (function pointer casts in the hash
# code); it is compiled with the standard flags but without -Werror.
$(BUILD)/gen/%.o: $(BUILD)/gen/%.c $(GEN_HDR)
	$(CC) -std=gnu11 $(OPT) -g $(SANFLAGS) -I$(BUILD)/gen -c $< -o $@

$(LCM_JAR): $(LCM_TYPES)
	@rm -rf $(BUILD)/gen/java && mkdir -p $(BUILD)/gen/java/classes
	lcm-gen --java --jpath $(BUILD)/gen/java $(LCM_TYPES)
	javac -nowarn -cp /usr/share/java/lcm.jar -d $(BUILD)/gen/java/classes \
	  $$(find $(BUILD)/gen/java -name '*.java')
	jar cf $@ -C $(BUILD)/gen/java/classes .

.PHONY: spy lcm-jar lcm-demo lcm-test
lcm-jar: $(LCM_JAR)

# Debian's lcm-spy script passes -Xincgc, which Java 9 and later refuse, so
# the spy's main class is started directly, with our types on the class
# path (jchart2d draws its charts when installed).
# The plan view plugin (mk/spy.mk) is on the class path too.
SPY_JAR := $(BUILD)/gen/mcplan-spy.jar
LCM_SPY_CP := /usr/share/java/lcm.jar$(if $(wildcard /usr/share/java/jchart2d.jar),:/usr/share/java/jchart2d.jar):$(LCM_JAR):$(SPY_JAR)
LCM_SPY := java -Djava.net.preferIPv4Stack=true -Xmx128m \
  $(if $(LCM_URL),-Dmcplan.lcm.url='$(LCM_URL)') -cp $(LCM_SPY_CP) lcm.spy.Spy
spy: $(LCM_JAR) $(SPY_JAR)
	$(LCM_SPY) $(if $(LCM_URL),--lcm-url='$(LCM_URL)')

LCM_DEMO_ARGS ?= --domain biped2d --planner mcds --terrain gaps \
                 --terrain-seed 7 --seed 7 --duration 30
lcm-demo: all
	@bash tools/lcm-demo.sh $(BUILD) $(LCM_DEMO_ARGS)

# (The live fuzzer, lcm-fuzz, is built by mk/fuzz.mk from tests/fuzz/lcm_live.c.)
all test-build: $(LCM_JAR)

# Faults a network has (docs/faults.md): success and action misses over LCM
# in real time under injected drops and delays, resumable (rows already in
# docs/figures/faults-runs.csv are skipped). Not part of make test.
#   make faults-measure [FAULTS_PARTS="biped biped-plan cassie"]
# The imperfect world over LCM in real time (docs/results/imperfect.md,
# "Over LCM"): mcplan-sim --robot with every world-side error against
# mcplan-planner --preset robot, 60 s a domain, resumable (rows already in
# docs/figures/imperfect-lcm.csv are skipped). Real time: run it at nice 0
# on a quiet machine. Not part of make test.
#   make imperfect-lcm [IMPERFECT_LCM_PARTS="biped2d cassie biped2d-exact cassie-exact"]
IMPERFECT_LCM_PARTS ?= biped2d cassie
.PHONY: imperfect-lcm
imperfect-lcm: all
	bash tools/imperfect-lcm.sh $(BUILD) $(IMPERFECT_LCM_PARTS)

FAULTS_PARTS ?= biped biped-plan cassie
.PHONY: faults-measure
faults-measure: all
	nice -n 19 bash tools/faults-measure.sh $(BUILD) $(FAULTS_PARTS)
