# host_sim (host_sim/README.md), on libhostdyn.a (host_sim/dyn, mk/hostdyn.mk), libadse.a and libadse_codec.a (codec/):
#   host_sim/world  the scheduler, the team's configuration, sensors, bus + link model, metrics, recorder
#   host_sim/lcm    the LCM transport: protocol, agent side, process supervision, event log, replay
#   host_sim/cli    the programs' command lines: option parser, commands, scenario files, built-ins
HS_DIRS := world lcm cli dyn
# in every host_sim program: option parser, scenarios, output files and the signal cleanup, agent configurations,
# message intake, the agent side of LCM
HS_CORE_SRC := $(addprefix host_sim/cli/,opts.c scenario.c scenario_json.c scenario_params.c scenario_camera.c scenario_link.c scenario_gen.c scenario_gen_graph.c builtins.c cleanup.c outfile.c) \
               $(addprefix host_sim/world/,agents.c rx.c clock.c link.c sparse_rigidity.c) \
               $(addprefix host_sim/lcm/,lcm_conv.c node.c lcm_auth.c)
# a run (host_sim run, adse_replay): the run command, the scheduler and its parts, both seams' implementations
HS_RUN_SRC := $(addprefix host_sim/cli/,cmd_run.c cmd_run_opts.c run_out.c run_watch.c summary.c) \
              $(addprefix host_sim/world/,world.c traj.c runner.c metrics.c live.c sensors.c bus.c recorder.c runner_inproc.c) \
              $(addprefix host_sim/lcm/,transport.c transport_end.c runner_lcm.c supervise.c eventlog.c lcmlog.c replay.c)
HS_SRC := $(addprefix host_sim/cli/,main.c cmd_scenarios.c cmd_params.c json_out.c) $(HS_RUN_SRC) $(HS_CORE_SRC)
HS_HDR := $(wildcard host_sim/*/*.h)
# the bearing-rigidity test at scenario load (world/sparse_rigidity.c): SuiteSparse's SPQR and CHOLMOD
SPARSE_CFLAGS := -I/usr/include/suitesparse
SPARSE_LDLIBS := -lspqr -lcholmod -lsuitesparseconfig
HS_CFLAGS := $(HOST_CFLAGS) -D_POSIX_C_SOURCE=200809L $(addprefix -Ihost_sim/,$(HS_DIRS)) $(CODEC_INC) $(SPARSE_CFLAGS)
HS_LIBS := $(B)/host/libhostdyn.a $(B)/host/libadse_tp.a $(B)/host/libadse_codec.a $(B)/host/libadse.a
LCM_LDLIBS := $(or $(shell pkg-config --libs lcm 2>/dev/null),-llcm)
HS_LDLIBS := -ljansson $(SPARSE_LDLIBS) -lsundials_cvode -lsundials_nvecserial $(LCM_LDLIBS) -lm
# $(call hs_obj,variant,sources): their objects in build/VARIANT/hs/
hs_obj = $(patsubst host_sim/%.c,$(B)/$(1)/hs/%.o,$(2))

$(B)/host/hs/%.o: host_sim/%.c $(HS_HDR) $(LIB_HDR) $(GEN_STAMP) | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -c $< -o $@

$(B)/bin/host_sim: $(call hs_obj,host,$(HS_SRC)) $(HS_LIBS)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $^ $(HS_LDLIBS) -o $@

# The version (the Makefile's VERSION) of every program: opts.c answers --version.
$(B)/host/hs/cli/opts.o $(B)/san/hs/cli/opts.o: Makefile
$(B)/host/hs/cli/opts.o $(B)/san/hs/cli/opts.o: HS_CFLAGS += -DADSE_VERSION='"$(VERSION)"'

host_sim: $(B)/bin/host_sim
.PHONY: host_sim
ALL_EXTRA += $(B)/bin/host_sim

# the sparse rigidity test and the scenario generators (cmocka), plain and ASan+UBSan
GEN_TEST_LIBS = $(call hs_obj,$(1),$(HS_CORE_SRC)) $(B)/$(1)/libadse_tp.a $(B)/$(1)/libadse_codec.a $(B)/$(1)/libadse.a
$(B)/host/tests-host/test_scenario_gen: tests/host/test_scenario_gen.c $(call GEN_TEST_LIBS,host) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -Itests/support $< $(call GEN_TEST_LIBS,host) -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
$(B)/san/tests-host/test_scenario_gen: tests/host/test_scenario_gen.c $(call GEN_TEST_LIBS,san) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) $(SAN) -O1 -Itests/support $< $(call GEN_TEST_LIBS,san) -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
test-scenario-gen: $(B)/host/tests-host/test_scenario_gen $(B)/san/tests-host/test_scenario_gen
	@sh scripts/run-tests.sh host $^
.PHONY: test-scenario-gen
TEST_EXTRA += test-scenario-gen

# the temporary output files against a planted link (open(2) wrapped: the test plants it mid-call)
$(B)/host/tests-host/test_outfile: tests/host/test_outfile.c $(call GEN_TEST_LIBS,host) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -Itests/support $< $(call GEN_TEST_LIBS,host) -Wl,--wrap=open -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
$(B)/san/tests-host/test_outfile: tests/host/test_outfile.c $(call GEN_TEST_LIBS,san) tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) $(SAN) -O1 -Itests/support $< $(call GEN_TEST_LIBS,san) -Wl,--wrap=open -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
test-outfile: $(B)/host/tests-host/test_outfile $(B)/san/tests-host/test_outfile
	@sh scripts/run-tests.sh host $^
.PHONY: test-outfile
TEST_EXTRA += test-outfile

$(B)/bin/bench_rigidity: tests/host/bench_rigidity.c tests/support/adse_bench.h $(call GEN_TEST_LIBS,host)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -Itests/support $< $(call GEN_TEST_LIBS,host) -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
bench-rigidity: $(B)/bin/bench_rigidity
	$(B)/bin/bench_rigidity
.PHONY: bench-rigidity
bench: bench-rigidity

# the agent step alone (make bench prints it through scripts/bench.sh)
$(B)/bin/bench_step: tests/host/bench_step.c tests/support/team.c tests/support/team.h tests/support/adse_bench.h $(call GEN_TEST_LIBS,host)
	@mkdir -p $(@D)
	$(CC) $(HS_CFLAGS) -Itests/support $< tests/support/team.c $(call GEN_TEST_LIBS,host) \
	    -lcmocka -ljansson $(SPARSE_LDLIBS) $(LCM_LDLIBS) -lm -o $@
bench-step: $(B)/bin/bench_step
	$(B)/bin/bench_step
.PHONY: bench-step
