# LCM transport: one process per agent (host_sim/README.md, "LCM channels").
#   host_sim/lcm/*.lcm      transport types, lcm-gen'd at build time (like codec/lcm, --c-no-pubsub)
#   build/bin/adse_agent    one agent as its own process
#   build/bin/adse_replay   the agents offline over a recorded LCM log
#   build/bin/adse_lcmlog2csv  an LCM log as CSV files
#   make test-lcm           byte-identical LCM / replay runs, hostile traffic (ASan+UBSan), netns, signed runs
#   make check-lcm-types    (part of make check) no strings, no variable-length arrays in any .lcm
TP_TYPES := $(GEN_DIR)/lcm/adse_transport.lcm
TP_STAMP := $(GEN_DIR)/.stamp-transport
TP_GEN_C := $(addprefix $(GEN_DIR)/,adse_sim_ctrl.c adse_agent_status.c adse_tick_input.c adse_nbr_telemetry.c \
              adse_agent_telemetry.c adse_tick_output.c adse_world_state.c)

$(TP_STAMP): $(TP_TYPES) $(GEN_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(GEN_DIR)
	lcm-gen -c --c-no-pubsub --c-cpath $(GEN_DIR) --c-hpath $(GEN_DIR) $(TP_TYPES)
	@for f in $(TP_GEN_C); do [ -f $$f ] || { echo "lcm.mk: lcm-gen did not write $$f (TP_GEN_C out of date?)" >&2; exit 1; }; done
	@touch $@

# The generated sources come with the stamp (without this a clean tree has no rule for them).
$(TP_GEN_C): $(TP_STAMP) ;

# $(call tp_rules,variant,extra cflags)
define tp_rules
$(B)/$(1)/tp/%.o: $(GEN_DIR)/%.c $(TP_STAMP)
	@mkdir -p $$(@D)
	$(CC) $(GEN_CFLAGS) $(2) -c $$< -o $$@
$(B)/$(1)/libadse_tp.a: $(patsubst $(GEN_DIR)/%.c,$(B)/$(1)/tp/%.o,$(TP_GEN_C))
	@rm -f $$@
	$(AR) rcs $$@ $$^
endef
$(eval $(call tp_rules,host,))
$(eval $(call tp_rules,test-asan,$(SAN)))

# adse_agent, adse_replay, adse_lcmlog2csv: a main in host_sim/cli and what it needs
HS_AGENT_SRC := host_sim/cli/agent_main.c host_sim/lcm/agent_proc.c $(HS_CORE_SRC)
HS_REPLAY_SRC := host_sim/cli/replay_main.c $(HS_RUN_SRC) $(HS_CORE_SRC)
HS_L2C_SRC := host_sim/cli/lcmlog2csv_main.c host_sim/lcm/log2csv.c host_sim/lcm/lcmlog.c $(HS_CORE_SRC)
AGENT_OBJ := $(call hs_obj,host,$(HS_AGENT_SRC))
# host_sim's objects include the generated headers
$(call hs_obj,host,$(HS_SRC) $(HS_AGENT_SRC) $(HS_REPLAY_SRC) $(HS_L2C_SRC)): $(TP_STAMP)

AGENT_LIBS := $(B)/host/libadse_tp.a $(B)/host/libadse_codec.a $(B)/host/libadse.a
$(B)/bin/adse_agent: $(AGENT_OBJ) $(AGENT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@

$(B)/bin/adse_replay: $(call hs_obj,host,$(HS_REPLAY_SRC)) $(HS_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ $(HS_LDLIBS) -o $@

$(B)/bin/adse_lcmlog2csv: $(call hs_obj,host,$(HS_L2C_SRC)) $(AGENT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@

LCM_BINS := $(B)/bin/adse_agent $(B)/bin/adse_replay $(B)/bin/adse_lcmlog2csv
lcm: $(LCM_BINS)
.PHONY: lcm
ALL_EXTRA += $(LCM_BINS)

# ---------------------------------------------------------------- sanitizer build of the LCM programs
# host_sim and adse_agent with ASan+UBSan (lib, codecs and host_sim objects instrumented; the
# physics library libhostdyn.a is linked as is) for the hostile-traffic test. (-O1 makes gcc see
# truncation paths in main.c's bounded snprintf calls that -O2 does not: -Wno-format-truncation.)
SAN_CFLAGS := $(HOST_CFLAGS) $(SAN) -O1
$(eval $(call lib_rules,san,$(SAN_CFLAGS)))
$(eval $(call codec_rules,san,$(CC),$(SAN_CFLAGS),$(SAN),$(AR),$(CODEC_SRC) $(CODEC_HOST_SRC)))
$(eval $(call tp_rules,san,$(SAN)))
$(B)/san/hs/%.o: host_sim/%.c $(HS_HDR) $(LIB_HDR) $(GEN_STAMP) $(TP_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) $(SAN) -O1 -Wno-format-truncation -c $< -o $@
$(B)/san/hs/hostile.o: tests/lcm/hostile.c $(HS_HDR) $(LIB_HDR) $(GEN_STAMP) $(TP_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) $(SAN) -O1 -Wno-format-truncation -c $< -o $@
SAN_LIBS := $(B)/san/libadse_tp.a $(B)/san/libadse_codec.a $(B)/san/libadse.a
$(B)/san/bin/host_sim: $(call hs_obj,san,$(HS_SRC)) $(B)/host/libhostdyn.a $(SAN_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN) $^ $(HS_LDLIBS) -o $@
$(B)/san/bin/adse_agent: $(call hs_obj,san,$(HS_AGENT_SRC)) $(SAN_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN) $^ -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
$(B)/san/bin/lcm_hostile: $(B)/san/hs/hostile.o $(call hs_obj,san,$(HS_CORE_SRC)) $(SAN_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN) $^ -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
$(B)/san/bin/adse_replay: $(call hs_obj,san,$(HS_REPLAY_SRC)) $(B)/host/libhostdyn.a $(SAN_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN) $^ $(HS_LDLIBS) -o $@
$(B)/san/bin/adse_lcmlog2csv: $(call hs_obj,san,$(HS_L2C_SRC)) $(SAN_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(SAN) $^ -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
SAN_BINS := $(B)/san/bin/host_sim $(B)/san/bin/adse_agent $(B)/san/bin/lcm_hostile
SAN_LOG_BINS := $(B)/san/bin/adse_replay $(B)/san/bin/adse_lcmlog2csv

# ---------------------------------------------------------------- tests and checks
test-lcm: $(LCM_BINS) $(B)/bin/host_sim $(SAN_BINS)
	@sh scripts/run-tests.sh cmd lcm -- sh scripts/in-netns.sh sh tests/scenario/test_lcm.sh $(B)/bin $(B)/san/bin
	@sh scripts/run-tests.sh cmd lcm-netns -- sh tests/scenario/test_netns.sh $(B)/bin
	@sh scripts/run-tests.sh cmd lcm-auth -- sh scripts/in-netns.sh sh tests/scenario/test_lcm_auth.sh $(B)/bin $(B)/san/bin
.PHONY: test-lcm
TEST_EXTRA += test-lcm

# the fault table (issue 16): each fault injected, its expected and observed outcome (needs root)
test-faults: $(LCM_BINS) $(B)/bin/host_sim $(B)/san/bin/lcm_hostile $(FW_OUT)/host/replay_host $(FW_T)/fault_stream
	@sh scripts/run-tests.sh cmd faults -- sh tests/scenario/test_faults.sh $(B)/bin $(B)/san/bin $(FW_OUT)
.PHONY: test-faults
TEST_EXTRA += test-faults

# corrupt, cut, foreign and forged logs: exit 2 with the reason, nothing written (plain and ASan+UBSan)
test-logs: $(LCM_BINS) $(B)/bin/host_sim $(SAN_LOG_BINS)
	@sh scripts/run-tests.sh cmd logs -- sh scripts/in-netns.sh sh tests/scenario/test_logs.sh $(B)/bin $(B)/san/bin
.PHONY: test-logs
TEST_EXTRA += test-logs
# outputs that cannot be lost or redirected: the folder lock, planted links, names and paths, signals, checks
# before the run, the log size warning (host_sim run, adse_replay, adse_lcmlog2csv)
test-outputs: $(LCM_BINS) $(B)/bin/host_sim
	@sh scripts/run-tests.sh cmd outputs -- sh scripts/in-netns.sh sh tests/scenario/test_outputs.sh $(B)/bin
.PHONY: test-outputs
TEST_EXTRA += test-outputs
# lcm-gen's C, Python and Java targets accept the types; a recorded log decodes with the Python ones
test-pydecode: $(B)/bin/host_sim $(B)/bin/adse_agent
	@sh scripts/run-tests.sh cmd lcm-pydecode -- $(PYTHON) tests/lcm/test_pydecode.py $(B)/bin $(TP_TYPES) $(LCM_TYPES)
.PHONY: test-pydecode
TEST_EXTRA += test-pydecode

check-lcm-types: $(LCM_TYPES) $(TP_TYPES)
	@sh scripts/check-lcm-types.sh --self-test
	@sh scripts/check-lcm-types.sh $(LCM_TYPES) $(TP_TYPES)
.PHONY: check-lcm-types
CHECK_EXTRA += check-lcm-types

# make bench prints the LCM run's real-time factor next to the in-process one
bench: $(B)/bin/adse_agent

# component test of node.c / lcm_conv.c (cmocka), plain and ASan+UBSan
NODE_TEST_OBJ = $(call hs_obj,$(1),$(HS_CORE_SRC))
$(B)/host/tests-host/test_node: tests/host/test_node.c $(call NODE_TEST_OBJ,host) $(AGENT_LIBS) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -Itests/support $< $(call NODE_TEST_OBJ,host) $(AGENT_LIBS) -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
$(B)/san/tests-host/test_node: tests/host/test_node.c $(call NODE_TEST_OBJ,san) $(SAN_LIBS) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) $(SAN) -O1 -Itests/support $< $(call NODE_TEST_OBJ,san) $(SAN_LIBS) -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
test-node: $(B)/host/tests-host/test_node $(B)/san/tests-host/test_node
	@sh scripts/run-tests.sh host $^
.PHONY: test-node
TEST_EXTRA += test-node
