# The robot-facing side: Python client types and the example
# (python/mcplan_watch.py), the portable-state measurement tool.
#   make python-types   lcm-gen --python into $(BUILD)/gen/python (in `all`)
#   make python-venv    a venv under $(BUILD)/pyenv with PyPI's lcm (network)
PY_TYPES := $(BUILD)/gen/python/mcplan/__init__.py
PY_VENV  := $(BUILD)/pyenv

$(PY_TYPES): $(LCM_TYPES)
	@rm -rf $(BUILD)/gen/python && mkdir -p $(BUILD)/gen/python
	lcm-gen --python --ppath $(BUILD)/gen/python $(LCM_TYPES)

# Never system-wide: the venv lives in the build folder.
$(PY_VENV)/.stamp:
	python3 -m venv $(PY_VENV)
	$(PY_VENV)/bin/pip install --disable-pip-version-check -q 'lcm>=1.5,<2'
	@touch $@

.PHONY: python-types python-venv
python-types: $(PY_TYPES)
python-venv: $(PY_VENV)/.stamp $(PY_TYPES)
all test-build: $(PY_TYPES)
# The Python client's test (tests/test_lcm_robot_integration.c) needs it.
test-build: $(PY_VENV)/.stamp

# The portable-state measurement program (src/apps/mcplan-robot-agree.c,
# built, not installed) and the robot-facing measurements (tools/robot-measure.sh;
# not in make test).
.PHONY: robot-measure
robot-measure: all
	bash tools/robot-measure.sh $(BUILD)
