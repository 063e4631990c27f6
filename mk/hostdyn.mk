# host_sim/dyn: quadrotor model, autopilot, CVODE fleet (and its N_Vector kernels) -> libhostdyn.a,
# bench_fleet, and the host component tests tests/host/test_{quad,fleet}.c. Independent of lib/
# (the tests only use the header-only tests/support/adse_test.h).
HOSTDYN_SRC  := $(addprefix host_sim/dyn/,quad.c autopilot.c fleet.c nvec_kernels.c)
HOSTDYN_HDR  := $(wildcard host_sim/dyn/*.h)
HOSTDYN_OBJ  := $(patsubst host_sim/dyn/%.c,$(B)/host/hostdyn/%.o,$(HOSTDYN_SRC))
HOSTDYN_LIB  := $(B)/host/libhostdyn.a
HOSTDYN_LIBS := -lsundials_cvode -lsundials_nvecserial -lm
HOSTDYN_TESTS := $(B)/host/tests-host/test_quad $(B)/host/tests-host/test_fleet

$(B)/host/hostdyn/%.o: host_sim/dyn/%.c $(HOSTDYN_HDR) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -Ihost_sim/dyn -c $< -o $@

$(HOSTDYN_LIB): $(HOSTDYN_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(B)/bin/bench_fleet: host_sim/dyn/bench_fleet.c $(HOSTDYN_LIB) $(HOSTDYN_HDR)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -DADSE_VERSION='"$(VERSION)"' -Ihost_sim/dyn $< $(HOSTDYN_LIB) $(HOSTDYN_LIBS) -o $@

$(B)/host/tests-host/%: tests/host/%.c $(HOSTDYN_LIB) $(HOSTDYN_HDR) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(TEST_DEFS) -Ihost_sim/dyn -Itests/support $< $(HOSTDYN_LIB) $(HOSTDYN_LIBS) -lcmocka -o $@

test-hostdyn: $(HOSTDYN_TESTS)
	@sh scripts/run-tests.sh host $^
.PHONY: test-hostdyn

bench-fleet: $(B)/bin/bench_fleet
	$(B)/bin/bench_fleet
.PHONY: bench-fleet

ALL_EXTRA  += $(HOSTDYN_LIB) $(B)/bin/bench_fleet
TEST_EXTRA += test-hostdyn
