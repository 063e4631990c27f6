# host_sim: the scheduler, sensors, bus, scenarios and CLI, on libhostdyn.a
# (vehicles + CVODE, mk/hostdyn.mk), libadse.a and libadse_codec.a.
HS_SRC := host_sim/main.c host_sim/scenario.c host_sim/world.c
# the LCM transport (mk/lcm.mk): one process per agent, logs, replay
HS_SRC += host_sim/agents.c host_sim/rx.c host_sim/lcm_conv.c host_sim/node.c host_sim/transport_lcm.c host_sim/replay.c
HS_HDR := $(wildcard host_sim/*.h)
HS_CFLAGS := $(HOST_CFLAGS) -D_POSIX_C_SOURCE=200809L -Ihost_sim $(CODEC_INC)
HS_LIBS := $(B)/host/libhostdyn.a $(B)/host/libadse_tp.a $(B)/host/libadse_codec.a $(B)/host/libadse.a
LCM_LDLIBS := $(or $(shell pkg-config --libs lcm 2>/dev/null),-llcm)
HS_LDLIBS := -ljansson -lsundials_cvode -lsundials_nvecserial $(LCM_LDLIBS) -lm

$(B)/host/hs/%.o: host_sim/%.c $(HS_HDR) $(LIB_HDR) $(GEN_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -c $< -o $@

$(B)/bin/host_sim: $(patsubst host_sim/%.c,$(B)/host/hs/%.o,$(HS_SRC)) $(HS_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ $(HS_LDLIBS) -o $@

host_sim: $(B)/bin/host_sim
.PHONY: host_sim
ALL_EXTRA += $(B)/bin/host_sim
