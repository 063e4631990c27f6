# LCM transport: one process per agent (host_sim/README.md, "LCM channels").
#   host_sim/lcm/*.lcm      transport types, lcm-gen'd at build time (like lib/msg, --c-no-pubsub)
#   build/bin/adse_agent    one agent as its own process
#   build/bin/adse_replay   the agents offline over a recorded LCM log
#   build/bin/adse_lcmlog2csv  an LCM log as CSV files
#   make test-lcm           byte-identical LCM / replay runs, hostile traffic (ASan+UBSan), netns
#   make check-lcm-types    (part of make check) no strings, no variable-length arrays in any .lcm
TP_TYPES := $(wildcard host_sim/lcm/*.lcm)
TP_STAMP := $(GEN_DIR)/.stamp-transport
TP_GEN_C := $(addprefix $(GEN_DIR)/,adse_sim_ctrl.c adse_agent_status.c adse_tick_input.c adse_nbr_telemetry.c \
              adse_agent_telemetry.c adse_tick_output.c adse_world_state.c)

$(TP_STAMP): $(TP_TYPES) $(GEN_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(GEN_DIR)
	lcm-gen -c --c-no-pubsub --c-cpath $(GEN_DIR) --c-hpath $(GEN_DIR) $(TP_TYPES)
	@for f in $(TP_GEN_C); do [ -f $$f ] || { echo "lcm.mk: lcm-gen did not write $$f (TP_GEN_C out of date?)" >&2; exit 1; }; done
	@touch $@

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

# host_sim's objects include the generated headers
$(patsubst host_sim/%.c,$(B)/host/hs/%.o,$(HS_SRC)) $(B)/host/hs/agent_main.o $(B)/host/hs/replay_main.o \
    $(B)/host/hs/lcmlog2csv.o $(B)/host/hs/main_nomain.o: $(TP_STAMP)

AGENT_OBJ := $(addprefix $(B)/host/hs/,agent_main.o agents.o rx.o lcm_conv.o node.o scenario.o)
AGENT_LIBS := $(B)/host/libadse_tp.a $(B)/host/libadse_msg.a $(B)/host/libadse.a
$(B)/bin/adse_agent: $(AGENT_OBJ) $(AGENT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ -ljansson $(LCM_LDLIBS) -lm -o $@

$(B)/host/hs/main_nomain.o: host_sim/main.c $(HS_HDR) $(LIB_HDR) $(GEN_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -DHS_CLI_NO_MAIN -c $< -o $@
$(B)/bin/adse_replay: $(B)/host/hs/replay_main.o $(B)/host/hs/main_nomain.o \
        $(patsubst host_sim/%.c,$(B)/host/hs/%.o,$(filter-out host_sim/main.c,$(HS_SRC))) $(HS_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ $(HS_LDLIBS) -o $@

$(B)/bin/adse_lcmlog2csv: $(addprefix $(B)/host/hs/,lcmlog2csv.o lcm_conv.o rx.o node.o agents.o scenario.o) $(AGENT_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ -ljansson $(LCM_LDLIBS) -lm -o $@

LCM_BINS := $(B)/bin/adse_agent $(B)/bin/adse_replay $(B)/bin/adse_lcmlog2csv
lcm: $(LCM_BINS)
.PHONY: lcm
ALL_EXTRA += $(LCM_BINS)
