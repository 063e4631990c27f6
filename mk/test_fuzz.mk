# (named test_fuzz.mk so that the Makefile reads it after host_sim.mk and lcm.mk, whose variables it uses)
# libFuzzer targets (tests/fuzz/, clang + Debian libfuzzer-14-dev): every source they reach is built
# with clang -fsanitize=fuzzer-no-link,address,undefined into build/fuzz/, the targets linked with
# -fsanitize=fuzzer,address,undefined.
#   make fuzz          each target FUZZ_SECONDS (60), or FUZZ_RUNS executions, from its committed corpus tests/fuzz/corpus/<t>/
#                      (new inputs go to build/fuzz/corpus/<t>/, crashes to build/fuzz/crash-<t>-*)
#   make test-fuzz     (part of make test) replay every committed corpus, then fuzz each target
#                      FUZZ_TEST_SECONDS (4)
#   FUZZ_TARGETS=...   a subset (msg frame agent scenario replay lcmlog lcmpkt)
FUZZ_CC ?= $(or $(shell command -v clang-14 2>/dev/null),clang)
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?=
FUZZ_TEST_SECONDS ?= 4
FUZZ_TARGETS ?= msg frame agent scenario replay lcmlog lcmpkt
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS := $(WARN) -O1 -g -fno-fast-math $(CFG_DEFS) -Ilib/include -I$(B)/gen -fsanitize=fuzzer-no-link $(FUZZ_SAN)
FUZZ_HS_CFLAGS := $(FUZZ_CFLAGS) -D_POSIX_C_SOURCE=200809L $(addprefix -Ihost_sim/,$(HS_DIRS)) $(CODEC_INC) $(SPARSE_CFLAGS)
FZ := $(B)/fuzz

$(FZ)/lib/%.o: lib/src/%.c $(LIB_HDR) $(LIB_INT_HDR) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -c $< -o $@
$(FZ)/libadse.a: $(patsubst lib/src/%.c,$(FZ)/lib/%.o,$(LIB_SRC))
	@rm -f $@
	$(AR) rcs $@ $^
$(eval $(call codec_rules,fuzz,$(FUZZ_CC),$(FUZZ_CFLAGS),$(FUZZ_SAN),$(AR),$(CODEC_SRC) $(CODEC_HOST_SRC)))
$(FZ)/tp/%.o: $(GEN_DIR)/%.c $(TP_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(GEN_CFLAGS) $(FUZZ_SAN) -c $< -o $@
$(FZ)/libadse_tp.a: $(patsubst $(GEN_DIR)/%.c,$(FZ)/tp/%.o,$(TP_GEN_C))
	@rm -f $@
	$(AR) rcs $@ $^
$(FZ)/hs/%.o: host_sim/%.c $(HS_HDR) $(LIB_HDR) $(GEN_STAMP) $(TP_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_HS_CFLAGS) -c $< -o $@
$(FZ)/t/%.o: tests/fuzz/%.c $(wildcard tests/fuzz/*.h) $(HS_HDR) $(LIB_HDR) $(CODEC_HDR) $(GEN_STAMP) $(TP_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_HS_CFLAGS) -Itests/fuzz -c $< -o $@

FUZZ_HS_OBJ := $(patsubst host_sim/%.c,$(FZ)/hs/%.o,$(HS_CORE_SRC) host_sim/lcm/lcmlog.c)
FUZZ_LIBS := $(FZ)/libadse_tp.a $(FZ)/libadse_codec.a $(FZ)/libadse.a
FUZZ_LINK = @mkdir -p $(@D); $(FUZZ_CC) -fsanitize=fuzzer $(FUZZ_SAN) $^ -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
$(FZ)/bin/fuzz_%: $(FZ)/t/fuzz_%.o $(FUZZ_HS_OBJ) $(FUZZ_LIBS)
	$(FUZZ_LINK)
# lcmpkt: its agent side, world side and shared parts, and the world's reply handlers (host_sim/lcm/transport.c
# with what it links: the event log, the child supervision, the runner's down-agent rule; the link model is in
# HS_CORE_SRC)
FUZZ_LCMPKT_OBJ := $(addprefix $(FZ)/t/,fuzz_lcmpkt.o lcmpkt_world.o lcmpkt_util.o) \
                   $(patsubst host_sim/%.c,$(FZ)/hs/%.o,$(addprefix host_sim/lcm/,transport.c eventlog.c supervise.c) host_sim/world/runner.c)
$(FZ)/bin/fuzz_lcmpkt: $(FUZZ_LCMPKT_OBJ) $(FUZZ_HS_OBJ) $(FUZZ_LIBS)
	$(FUZZ_LINK)
FUZZ_BINS := $(addprefix $(FZ)/bin/fuzz_,$(FUZZ_TARGETS))
fuzz-build: $(FUZZ_BINS)

fuzz: $(FUZZ_BINS)
	@echo "fuzz: ADSE_FUZZ_AGENT_FINITE=$${ADSE_FUZZ_AGENT_FINITE:-1} (0: the agent target does not check finiteness, tests/fuzz/README.md)"
	@FUZZ_RUNS=$(FUZZ_RUNS) sh scripts/run-fuzz.sh $(FZ) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
# FUZZ_AGENT_FINITE=1: the agent target checks that accepted inputs keep the outputs finite (the
# inputs of tests/fuzz/known/ broke it until lib bounded its inputs physically: max_speed_mps etc.)
FUZZ_AGENT_FINITE ?= 1
test-fuzz: $(FUZZ_BINS)
	@ADSE_FUZZ_AGENT_FINITE=$(FUZZ_AGENT_FINITE) sh scripts/run-tests.sh cmd fuzz -- \
	    sh scripts/run-fuzz.sh $(FZ) $(FUZZ_TEST_SECONDS) $(FUZZ_TARGETS)
.PHONY: fuzz fuzz-build test-fuzz
TEST_EXTRA += test-fuzz
# the objects are pattern-rule intermediates: keep them
.SECONDARY: $(FUZZ_HS_OBJ) $(FUZZ_LCMPKT_OBJ) $(patsubst %,$(FZ)/t/fuzz_%.o,$(FUZZ_TARGETS))
