# Structure gates of `make check` (besides check-lib in the Makefile and check-lcm-types in lcm.mk):
#   check-format    every project C file as .clang-format says (scripts/check-format.sh)
#   check-includes  the layer arrows: lib -> nothing, host_sim <-/-> firmware, codec -> lib only
#                   (scripts/check-includes.sh, after its --self-test on planted violations)
#   check-size      no function over 80 lines, no file over 450 in lib/ host_sim/ codec/
#                   (scripts/check-size.py; --list prints every function's length)
CHECK_EXTRA += check-format check-includes check-size

check-format: $(DEPS_STAMP)
	@sh scripts/check-format.sh
.PHONY: check-format

check-includes:
	@sh scripts/check-includes.sh --self-test
	@sh scripts/check-includes.sh
.PHONY: check-includes

check-size:
	@$(PYTHON) scripts/check-size.py --self-test
	@$(PYTHON) scripts/check-size.py
.PHONY: check-size

# ---------------------------------------------------------------- clang-tidy beyond lib/
#   check-tidy      host_sim/, firmware/ (host-built parts and, as the M4F build, the boards),
#                   codec/ when present; each parsed with its component's -D/-I flags
CHECK_EXTRA += check-tidy
tidy_flags = $(filter -D% -I%,$(1))
TIDY_HS_SRC = $(sort $(shell find host_sim -name '*.c'))
TIDY_FW_SRC = $(sort $(wildcard firmware/src/*.c firmware/replay/*.c))
TIDY_CODEC_SRC = $(sort $(shell find codec -name '*.c' 2>/dev/null))
TIDY_CODEC_INC = $(addprefix -I,$(sort $(shell find codec -type d 2>/dev/null)))

check-tidy: $(DEPS_STAMP) $(GEN_STAMP) $(TP_STAMP)
	@rc=0; t="env B=$(B) sh scripts/check-tidy.sh"; \
	$$t host_sim "$(call tidy_flags,$(HS_CFLAGS)) -DADSE_VERSION=\"$(VERSION)\"" $(TIDY_HS_SRC) || rc=1; \
	$$t firmware-host "$(call tidy_flags,$(FW_HOST_CFLAGS))" $(TIDY_FW_SRC) || rc=1; \
	$$t --cross firmware-qemu "$(call tidy_flags,$(FW_CROSS_CFLAGS)) -Ifirmware/boards/qemu-mps2-an386 \
	    -DADSE_BOARD_NUM_IRQ=32" $(wildcard firmware/boards/common/*.c firmware/boards/qemu-mps2-an386/*.c) || rc=1; \
	$$t --cross firmware-stm32 "$(call tidy_flags,$(FW_CROSS_CFLAGS)) -Ifirmware/boards/stm32f405 \
	    -DADSE_BOARD_NUM_IRQ=96" $(wildcard firmware/boards/stm32f405/*.c) || rc=1; \
	if [ -n "$(TIDY_CODEC_SRC)" ]; then $$t codec "$(call tidy_flags,$(HOST_CFLAGS)) $(TIDY_CODEC_INC) -I$(GEN_DIR)" \
	    $(TIDY_CODEC_SRC) || rc=1; fi; \
	exit $$rc
.PHONY: check-tidy
