# host_sim physics: quadrotor model, autopilot, CVODE fleet -> libhostdyn.a, bench_fleet,
# and the host component tests tests/host/test_{quad,fleet}.c. Independent of lib/ (the
# tests only use the header-only tests/support/adse_test.h).
HOSTDYN_SRC  := host_sim/quad.c host_sim/autopilot.c host_sim/fleet.c
HOSTDYN_HDR  := host_sim/quad.h host_sim/autopilot.h host_sim/fleet.h
HOSTDYN_OBJ  := $(patsubst host_sim/%.c,$(B)/host/hostdyn/%.o,$(HOSTDYN_SRC))
HOSTDYN_LIB  := $(B)/host/libhostdyn.a
HOSTDYN_LIBS := -lsundials_cvode -lsundials_nvecserial -lm
HOSTDYN_TESTS := $(B)/host/tests-host/test_quad $(B)/host/tests-host/test_fleet

$(B)/host/hostdyn/%.o: host_sim/%.c $(HOSTDYN_HDR) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -Ihost_sim -c $< -o $@

$(HOSTDYN_LIB): $(HOSTDYN_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(B)/bin/bench_fleet: host_sim/bench_fleet.c $(HOSTDYN_LIB) $(HOSTDYN_HDR)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -Ihost_sim $< $(HOSTDYN_LIB) $(HOSTDYN_LIBS) -o $@

$(B)/host/tests-host/%: tests/host/%.c $(HOSTDYN_LIB) $(HOSTDYN_HDR) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(TEST_DEFS) -Ihost_sim -Itests/support $< $(HOSTDYN_LIB) $(HOSTDYN_LIBS) -lcmocka -o $@

test-hostdyn: $(HOSTDYN_TESTS)
	@sh scripts/run-tests.sh host $^
.PHONY: test-hostdyn

bench-fleet: $(B)/bin/bench_fleet
	$(B)/bin/bench_fleet
.PHONY: bench-fleet

ALL_EXTRA  += $(HOSTDYN_LIB) $(B)/bin/bench_fleet
TEST_EXTRA += test-hostdyn
