# codec/: the bytes on the wire and on disk, on lib only (codec/README.md).
#   codec/lcm/      the agent message over LCM (lcm-gen at build time)
#   codec/replay/   the replay stream format (adse_replay.h) and its host-side writer
#   codec/sensor/   body-frame sensor data -> adse_agent_input_t (the de-rotation)
#   codec/auth/     SipHash-2-4 and the signing envelope (adse_auth.h)
#   codec/frame/    the message as radio frames of a stated MTU, with the sender's scheduler (adse_frame.h)
# One archive per variant, $(B)/<variant>/libadse_codec.a; the host variants also hold the
# stream writer (stdio), the m4f one does not.
GEN_DIR := $(B)/gen
GEN_STAMP := $(GEN_DIR)/.stamp
# The .lcm types are templates sized by the build's maxima (codec/lcm/adse_agent_msg.lcm.in):
# one encoded adse.agent_msg is 119 + 30 NBR bytes (adse_msg_lcm.h, ADSE_MSG_WIRE_SIZE).
LCM_WIRE := $(shell echo $$((119 + 30 * $(NBR))))
LCM_SUBST := sed -e 's/@NBR@/$(NBR)/g' -e 's/@AGENTS@/$(AGENTS)/g' -e 's/@RX@/$(shell echo $$((2 * $(NBR))))/g' \
             -e 's/@WIRE@/$(LCM_WIRE)/g'
LCM_TYPES := $(GEN_DIR)/lcm/adse_agent_msg.lcm
$(GEN_DIR)/lcm/%.lcm: codec/lcm/%.lcm.in mk/codec.mk
	@mkdir -p $(@D)
	$(LCM_SUBST) $< > $@.tmp && mv $@.tmp $@
$(GEN_DIR)/lcm/%.lcm: host_sim/lcm/%.lcm.in mk/codec.mk
	@mkdir -p $(@D)
	$(LCM_SUBST) $< > $@.tmp && mv $@.tmp $@
# Generated code is not ours: compile it without the strict warning set.
GEN_CFLAGS := -std=c99 -O2 -g -w -I$(GEN_DIR)
CODEC_INC := -Icodec/lcm -Icodec/replay -Icodec/sensor -Icodec/auth -Icodec/frame -I$(GEN_DIR)
CODEC_HDR := $(wildcard codec/*/*.h)

$(GEN_STAMP): $(LCM_TYPES) | $(DEPS_STAMP)
	@mkdir -p $(GEN_DIR)
	lcm-gen -c --c-no-pubsub --c-cpath $(GEN_DIR) --c-hpath $(GEN_DIR) $(LCM_TYPES)
	@touch $@
MSG_GEN_C = $(GEN_DIR)/adse_agent_msg.c

# Our codec sources per directory (replay_write.c: host variants only).
CODEC_SRC := codec/lcm/adse_msg_lcm.c codec/replay/replay_fmt.c codec/sensor/sensor.c codec/auth/siphash.c codec/auth/auth.c \
             codec/frame/frame.c
CODEC_HOST_SRC := codec/replay/replay_write.c

define codec_cc
@mkdir -p $(@D)
$(CODEC_CC) -c $< -o $@
endef
# $(call codec_rules,variant,cc,cflags,gen_extra_cflags,ar,sources)
define codec_rules
$(B)/$(1)/codec/gen_agent_msg.o: $(GEN_STAMP)
	@mkdir -p $$(@D)
	$(2) $(GEN_CFLAGS) $(4) -c $$(MSG_GEN_C) -o $$@
$(B)/$(1)/codec/%.o: codec/lcm/%.c $(CODEC_HDR) $(GEN_STAMP) $(LIB_HDR)
	$$(codec_cc)
$(B)/$(1)/codec/%.o: codec/replay/%.c $(CODEC_HDR) $(GEN_STAMP) $(LIB_HDR)
	$$(codec_cc)
$(B)/$(1)/codec/%.o: codec/sensor/%.c $(CODEC_HDR) $(GEN_STAMP) $(LIB_HDR)
	$$(codec_cc)
$(B)/$(1)/codec/%.o: codec/auth/%.c $(CODEC_HDR) $(GEN_STAMP) $(LIB_HDR)
	$$(codec_cc)
$(B)/$(1)/codec/%.o: codec/frame/%.c $(CODEC_HDR) $(GEN_STAMP) $(LIB_HDR)
	$$(codec_cc)
$(B)/$(1)/codec/%.o: CODEC_CC := $(2) $(3) $(CODEC_INC)
$(B)/$(1)/libadse_codec.a: $(B)/$(1)/codec/gen_agent_msg.o $(patsubst %.c,$(B)/$(1)/codec/%.o,$(notdir $(6)))
	@rm -f $$@
	$(5) rcs $$@ $$^
endef
$(eval $(call codec_rules,host,$(CC),$(HOST_CFLAGS),,$(AR),$(CODEC_SRC) $(CODEC_HOST_SRC)))
$(eval $(call codec_rules,test-float,$(CC),$(HOST_CFLAGS) $(TEST_DEFS),,$(AR),$(CODEC_SRC) $(CODEC_HOST_SRC)))
$(eval $(call codec_rules,test-asan,$(CC),$(HOST_CFLAGS) $(TEST_DEFS) $(SAN) -O1,$(SAN),$(AR),$(CODEC_SRC) $(CODEC_HOST_SRC)))
# Cortex-M4F: the generated codec at -O3. It (de)serialises field by field through
# lcm_coretypes.h's per-element byte loops, the largest single cost of the 500 Hz tick
# (one decode per received frame); -O3 unrolls those loops: measured on the paper-1
# agent-0 stream, -1000 instructions per tick for +1.1 KiB flash (-Os: +1500 insn/tick;
# -O2 -funroll-loops: -120 more than -O3 for +450 B; lib or the wrapper at -O2 did not pay).
$(eval $(call codec_rules,m4f,$(CROSS_CC),$(CROSS_CFLAGS),$(CROSS_ARCH) -ffunction-sections -fdata-sections -O3,$(CROSS_AR),$(CODEC_SRC)))

# The cross-built LCM codec includes <lcm/lcm_coretypes.h> (header-only); the cross compiler
# does not search /usr/include, so give it a directory holding just that header.
CODEC_LCM_HDR := $(firstword $(wildcard $(shell pkg-config --variable=includedir lcm 2>/dev/null)/lcm/lcm_coretypes.h) /usr/include/lcm/lcm_coretypes.h)
CODEC_LCM_INC := $(abspath $(B)/m4f/lcm-include)
$(CODEC_LCM_INC)/lcm/lcm_coretypes.h: $(CODEC_LCM_HDR)
	@mkdir -p $(@D)
	cp $< $@
$(B)/m4f/codec/gen_agent_msg.o $(B)/m4f/codec/adse_msg_lcm.o: export C_INCLUDE_PATH := $(CODEC_LCM_INC)
$(B)/m4f/codec/gen_agent_msg.o $(B)/m4f/codec/adse_msg_lcm.o: | $(CODEC_LCM_INC)/lcm/lcm_coretypes.h

codec: $(B)/host/libadse_codec.a
.PHONY: codec
ALL_EXTRA += codec

# ---------------------------------------------------------------- tests (cmocka), float and ASan+UBSan
CODEC_TESTS := $(patsubst tests/codec/%.c,%,$(sort $(wildcard tests/codec/test_*.c)))
# $(call codec_test_rules,variant,cflags)
define codec_test_rules
$(B)/$(1)/tests-codec/%: tests/codec/%.c $(B)/$(1)/libadse_codec.a $(B)/$(1)/libadse.a $(CODEC_HDR) \
        tests/support/adse_test.h $(LIB_HDR)
	@mkdir -p $$(@D)
	$$(CC) $(2) -D_POSIX_C_SOURCE=200809L $(CODEC_INC) -Itests/support $$< $(B)/$(1)/libadse_codec.a \
	    $(B)/$(1)/libadse.a $$(CODEC_TEST_LIBS) -lcmocka -lm -o $$@
endef
# test_auth compares SipHash-2-4 with libsodium's (only the test links it; the codec has no dependency)
$(B)/%/tests-codec/test_auth: CODEC_TEST_LIBS := -lsodium
$(eval $(call codec_test_rules,test-float,$(HOST_CFLAGS) $(TEST_DEFS)))
$(eval $(call codec_test_rules,test-asan,$(HOST_CFLAGS) $(TEST_DEFS) $(SAN) -O1))
CODEC_TEST_BINS := $(foreach v,test-float test-asan,$(addprefix $(B)/$(v)/tests-codec/,$(CODEC_TESTS)))
test-codec: $(CODEC_TEST_BINS)
	@sh scripts/run-tests.sh codec $^
.PHONY: test-codec
TEST_EXTRA += test-codec
