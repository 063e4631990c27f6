# The main job, scenario tests and benchmarks.
OUT ?= out
HOST_SIM := $(B)/bin/host_sim

# make run: paper-1..4 (the paper's Sect. V-A and V-B) and field-1 (a real camera and radio at once:
# host_sim list) with their plots and a comparison table in out/.
run: $(DEPS_STAMP) $(HOST_SIM) $(LCM_BINS) $(B)/bin/bench_fleet
	@mkdir -p $(OUT)
	$(HOST_SIM) run --scenario paper-1 --out $(OUT)/paper-1
	$(HOST_SIM) run --scenario paper-2 --out $(OUT)/paper-2
	$(HOST_SIM) run --scenario paper-3 --out $(OUT)/paper-3
	$(HOST_SIM) run --scenario paper-4 --out $(OUT)/paper-4
	$(HOST_SIM) run --scenario field-1 --out $(OUT)/field-1
	$(PYTHON) tools/plot_fig3.py --case1 $(OUT)/paper-1 --case2 $(OUT)/paper-2 --out $(OUT)/fig3.png
	$(PYTHON) tools/plot_fig4.py --case3 $(OUT)/paper-3 --case4 $(OUT)/paper-4 --out $(OUT)/fig4.png
	$(HOST_SIM) show paper-1 > $(OUT)/paper-1/scenario.json
	$(HOST_SIM) show paper-4 > $(OUT)/paper-4/scenario.json
	$(PYTHON) tools/plot_traj.py $(OUT)/paper-1 --scenario $(OUT)/paper-1/scenario.json --out $(OUT)/traj-paper-1.png --gif $(OUT)/team-paper-1.gif
	$(PYTHON) tools/plot_traj.py $(OUT)/paper-4 --scenario $(OUT)/paper-4/scenario.json --out $(OUT)/traj-paper-4.png
	$(PYTHON) tools/compare.py $(OUT)/paper-1 $(OUT)/paper-2 $(OUT)/paper-3 $(OUT)/paper-4 $(OUT)/field-1 --markdown $(OUT)/comparison.md
	@echo "results: $(OUT)/paper-1 .. $(OUT)/paper-4, $(OUT)/field-1, plots: $(OUT)/fig3.png $(OUT)/fig4.png $(OUT)/traj-paper-1.png $(OUT)/traj-paper-4.png $(OUT)/team-paper-1.gif, table: $(OUT)/comparison.md"
.PHONY: run

# Scenario tests: the CLI contract, then the paper-level outcomes, then the golden CSVs
# (tests/golden/README.md).
test-scenario: $(HOST_SIM) $(LCM_BINS) $(B)/bin/bench_fleet
	@sh scripts/run-tests.sh cmd scenario-cli -- sh tests/scenario/test_cli.sh $(HOST_SIM)
	@sh scripts/run-tests.sh cmd scenario-paper -- sh tests/scenario/test_paper.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-formation -- sh tests/scenario/test_formation.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-camera -- sh tests/scenario/test_camera.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-link -- sh tests/scenario/test_link.sh $(HOST_SIM) $(PYTHON) $(B)/bin/adse_agent
	@sh scripts/run-tests.sh cmd scenario-generate -- sh tests/scenario/test_generate.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-noise -- sh tests/scenario/test_noise.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-clocks -- sh tests/scenario/test_clocks.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-broadcast -- sh tests/scenario/test_broadcast.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-latency -- sh tests/scenario/test_latency.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-frames -- sh tests/scenario/test_frames.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-params-sweep -- sh tests/scenario/test_params_sweep.sh $(HOST_SIM) $(PYTHON)
	@sh scripts/run-tests.sh cmd scenario-golden -- $(PYTHON) tools/golden.py --check $(HOST_SIM)
	@sh scripts/run-tests.sh cmd install -- sh tests/scenario/test_install.sh
.PHONY: test-scenario
TEST_EXTRA += test-scenario

test-tools:
	@sh scripts/run-tests.sh cmd tools -- $(PYTHON) tools/test_tools.py
.PHONY: test-tools
TEST_EXTRA += test-tools

# The study runner on Dask (tools/sweep.py): 2 s runs on a local cluster, a started scheduler and
# two workers, and interrupted studies (tests/sweep/test_sweep.py).
test-sweep: $(HOST_SIM)
	@sh scripts/run-tests.sh cmd sweep -- $(PYTHON) tests/sweep/test_sweep.py $(HOST_SIM)
.PHONY: test-sweep
TEST_EXTRA += test-sweep

# make bench: real-time factor of paper-1 (6 agents, 20 s simulated) in-process and over LCM, the
# fleet alone, the agent step alone (scripts/bench.sh says how each is measured).
bench: $(DEPS_STAMP) $(HOST_SIM) $(B)/bin/bench_fleet $(B)/bin/bench_step
	@sh scripts/bench.sh $(HOST_SIM) $(B)/bin/bench_fleet $(B)/bin/bench_step
.PHONY: bench
