# Builds of other neighbour maxima (lib/include/adse/config.h, issue 13), each in its own tree:
#   NBR=16 (build/nbr16-agents8/): the library's unit tests and the codecs' tests, float;
#   NBR=32 AGENTS=15 (build/nbr32-agents15/): the same, the unit tests also under ASan+UBSan, and its
#          host_sim flying a complete graph on 8 agents, which the default build refuses, and a random
#          team of 15 (tests/scenario/test_nbr.sh). 15: the LCM transport's signing envelope
#          (host_sim/lcm/lcm_auth.h).
# Results go to the one summary of make test.
NBR_WIDE_B := build/nbr32-agents15
NBR_CODEC_FLOAT := $(filter $(B)/test-float/%,$(CODEC_TEST_BINS))
test-nbr-float: $(UNIT_BINS_test-float) $(NBR_CODEC_FLOAT)
	@sh scripts/run-tests.sh unit $(UNIT_BINS_test-float)
	@sh scripts/run-tests.sh codec $(NBR_CODEC_FLOAT)
test-nbr-asan: $(UNIT_BINS_test-asan)
	@sh scripts/run-tests.sh unit $^
test-nbr: $(DEPS_STAMP) $(B)/bin/host_sim
	@$(MAKE) --no-print-directory NBR=16 test-nbr-float
	@$(MAKE) --no-print-directory NBR=32 AGENTS=15 test-nbr-float test-nbr-asan $(NBR_WIDE_B)/bin/host_sim
	@sh scripts/run-tests.sh cmd scenario-nbr -- sh tests/scenario/test_nbr.sh $(B)/bin/host_sim \
	    $(NBR_WIDE_B)/bin/host_sim
.PHONY: test-nbr test-nbr-float test-nbr-asan
ifeq ($(NBR)-$(AGENTS),6-8)
TEST_EXTRA += test-nbr
endif
