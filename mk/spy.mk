# The lcm-spy plan view (java/mcplan/spy/): a plugin jar of its own next to
# the types jar; `make spy` (mk/lcm.mk) puts both on lcm-spy's class path.
#   make spy-shot   build/spy-plan.png: lcm-spy with the plugin under xvfb
#                   on a lockstep run, the picture checked pixel by pixel
SPY_SRC := $(sort $(wildcard java/mcplan/spy/*.java))
SPY_JAR ?= $(BUILD)/gen/mcplan-spy.jar

# Warnings are errors here too.
$(SPY_JAR): $(SPY_SRC) $(LCM_JAR)
	@rm -rf $(BUILD)/gen/spy && mkdir -p $(BUILD)/gen/spy
	javac -Xlint:all -Werror -cp /usr/share/java/lcm.jar:$(LCM_JAR) \
	  -d $(BUILD)/gen/spy $(SPY_SRC)
	jar cf $@ -C $(BUILD)/gen/spy .

.PHONY: spy-jar spy-shot
spy-jar: $(SPY_JAR)
all test-build: $(SPY_JAR)

spy-shot: all
	bash tools/spy-shot.sh $(BUILD) build/spy-plan.png
