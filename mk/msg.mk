# LCM message codec: lcm-gen at build time, then libadse_msg.a per variant.
LCM_TYPES := $(wildcard lib/msg/*.lcm)
GEN_DIR := $(B)/gen
GEN_STAMP := $(GEN_DIR)/.stamp
# Generated code is not ours: compile it without the strict warning set.
GEN_CFLAGS := -std=c99 -O2 -g -w -I$(GEN_DIR)

$(GEN_STAMP): $(LCM_TYPES) | $(DEPS_STAMP)
	@mkdir -p $(GEN_DIR)
	lcm-gen -c --c-no-pubsub --c-cpath $(GEN_DIR) --c-hpath $(GEN_DIR) $(LCM_TYPES)
	@touch $@
MSG_GEN_C = $(GEN_DIR)/adse_agent_msg.c

# $(call msg_rules,variant,cc,cflags,gen_extra_cflags,ar)
define msg_rules
$(B)/$(1)/msg/gen_agent_msg.o: $(GEN_STAMP)
	@mkdir -p $$(@D)
	$(2) $(GEN_CFLAGS) $(4) -c $$(MSG_GEN_C) -o $$@
$(B)/$(1)/msg/adse_msg_lcm.o: lib/msg/adse_msg_lcm.c lib/msg/adse_msg_lcm.h $(GEN_STAMP) $(LIB_HDR)
	@mkdir -p $$(@D)
	$(2) $(3) -I$(GEN_DIR) -Ilib/msg -c $$< -o $$@
$(B)/$(1)/libadse_msg.a: $(B)/$(1)/msg/gen_agent_msg.o $(B)/$(1)/msg/adse_msg_lcm.o
	@rm -f $$@
	$(5) rcs $$@ $$^
endef
$(eval $(call msg_rules,host,$(CC),$(HOST_CFLAGS),,$(AR)))
$(eval $(call msg_rules,test-float,$(CC),$(HOST_CFLAGS) $(TEST_DEFS),,$(AR)))
$(eval $(call msg_rules,test-asan,$(CC),$(HOST_CFLAGS) $(TEST_DEFS) $(SAN) -O1,$(SAN),$(AR)))
# Cortex-M4F: the generated codec at -O3. It (de)serialises field by field through
# lcm_coretypes.h's per-element byte loops, the largest single cost of the 500 Hz tick
# (one decode per received frame); -O3 unrolls those loops: measured on the paper-1
# agent-0 stream, -1000 instructions per tick for +1.1 KiB flash (-Os: +1500 insn/tick;
# -O2 -funroll-loops: -120 more than -O3 for +450 B; lib or the wrapper at -O2 did not pay).
$(eval $(call msg_rules,m4f,$(CROSS_CC),$(CROSS_CFLAGS),$(CROSS_ARCH) -ffunction-sections -fdata-sections -O3,$(CROSS_AR)))

msg: $(B)/host/libadse_msg.a
.PHONY: msg
ALL_EXTRA += msg
