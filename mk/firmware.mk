# Firmware: the fixed-rate loop + HAL + board ports (firmware/README.md).
#
#   make firmware          both images under $(B)/firmware/<board>/ (ELF, map, size report),
#                          allocator-symbol check; plus the host replay runner
#   make firmware-report   flash / static RAM of lib + loop, worst-case tick stack,
#                          instructions per tick under QEMU -icount (FW_STREAM=IN.adri to
#                          measure a host_sim recording instead of the synthetic stream)
#   make test-target       QEMU images (mps2-an386; stm32f405 on netduinoplus2) vs host replay runner
#                          on the same streams (tests/target/)

FW_OUT := $(B)/firmware
FW_BOARDS := qemu-mps2-an386 stm32f405 stm32f405-noauth stm32f405-replay
QEMU_ARM ?= qemu-system-arm
FW_QEMU := $(QEMU_ARM) -M mps2-an386 -nographic -semihosting-config enable=on,target=native
# QEMU 7.2's netduinoplus2: an STM32F405RG (USART1 = the first serial port = stdout with -nographic)
FW_QEMU_STM32 := $(QEMU_ARM) -M netduinoplus2 -nographic -semihosting-config enable=on,target=native

FW_INC := -Ifirmware/include -Ifirmware/src $(CODEC_INC)
FW_CROSS_CFLAGS := $(CROSS_CFLAGS) $(FW_INC) -Ifirmware/boards/common
FW_LDFLAGS := $(CROSS_ARCH) -nostartfiles --specs=nano.specs -Wl,--gc-sections -Lfirmware/boards/common
FW_LIBS := $(B)/m4f/libadse_codec.a $(B)/m4f/libadse.a -lm -lc -lgcc
FW_HDR := $(wildcard firmware/include/*.h firmware/src/*.h firmware/boards/common/*.h) $(LIB_HDR) $(CODEC_HDR)

# Allocator symbols that must not be in an image (defined or referenced).
FW_ALLOC_RE := ' (malloc|free|calloc|realloc|reallocf|memalign|valloc|pvalloc|aligned_alloc|posix_memalign|_malloc_r|_free_r|_calloc_r|_realloc_r|_memalign_r|_sbrk|_sbrk_r|sbrk|__malloc_lock|_malloc_trim_r|mallinfo)$$'

# ---------------------------------------------------------------- cross objects
# Board-independent firmware sources, built once for the M4F.
FW_CORE := loop replay_hal replay_auth
$(FW_OUT)/m4f/%.o: firmware/src/%.c $(FW_HDR) $(B)/gen/.stamp
	@mkdir -p $(@D)
	$(CROSS_CC) $(FW_CROSS_CFLAGS) -c $< -o $@

# Board-shared sources (firmware/boards/common/), built once for the M4F.
$(FW_OUT)/m4f/common/%.o: firmware/boards/common/%.c $(FW_HDR)
	@mkdir -p $(@D)
	$(CROSS_CC) $(FW_CROSS_CFLAGS) -c $< -o $@
FW_REPLAY_OBJS := $(addprefix $(FW_OUT)/m4f/,$(addsuffix .o,$(FW_CORE))) \
                  $(addprefix $(FW_OUT)/m4f/common/,replay_run.o semihost.o)

# $(call fw_image,image,board (folder under firmware/boards/),board sources (basenames),
#                 other objects,num_irq,linker script under the board's folder)
define fw_image
$(FW_OUT)/$(1)/obj/%.o: firmware/boards/$(2)/%.c $(FW_HDR) $(wildcard firmware/boards/$(2)/*.h)
	@mkdir -p $$(@D)
	$(CROSS_CC) $(FW_CROSS_CFLAGS) -Ifirmware/boards/$(2) -c $$< -o $$@
$(FW_OUT)/$(1)/obj/cm4_startup.o: firmware/boards/common/cm4_startup.c
	@mkdir -p $$(@D)
	$(CROSS_CC) $(FW_CROSS_CFLAGS) -DADSE_BOARD_NUM_IRQ=$(5) -c $$< -o $$@
FW_OBJS_$(1) := $(FW_OUT)/$(1)/obj/cm4_startup.o $(addprefix $(FW_OUT)/$(1)/obj/,$(addsuffix .o,$(3))) $(4)
$(FW_OUT)/$(1)/adse-$(1).elf: $$(FW_OBJS_$(1)) $(B)/m4f/libadse.a $(B)/m4f/libadse_codec.a \
        firmware/boards/$(2)/$(6) firmware/boards/common/cm4.ld.inc
	$(CROSS_CC) $(FW_LDFLAGS) -T firmware/boards/$(2)/$(6) -Wl,-Map=$(FW_OUT)/$(1)/adse-$(1).map \
	    $$(FW_OBJS_$(1)) $(FW_LIBS) -o $$@
	@if arm-none-eabi-nm $$@ | grep -E $$(FW_ALLOC_RE); then \
	    echo "error: $$@ contains allocator symbols (above)" >&2; rm -f $$@; exit 1; fi
	@$(CROSS_SIZE) -A $$@ > $(FW_OUT)/$(1)/size.txt
	@$(CROSS_SIZE) $$@ >> $(FW_OUT)/$(1)/size.txt
	@echo "== $(1): $$@ (no allocator symbol)"; $(CROSS_SIZE) $$@
endef
$(eval $(call fw_image,qemu-mps2-an386,qemu-mps2-an386,main,$(FW_REPLAY_OBJS),32,link.ld))
# The flight image (HAL porting stubs; the budget figures) and the same board replaying under QEMU.
$(eval $(call fw_image,stm32f405,stm32f405,board clock,$(FW_OUT)/m4f/loop.o,96,link.ld))
# The flight image built without the signing code (loop.h: -DADSE_LOOP_AUTH=0): the report's
# "signing off" flash, RAM and stack figures.
$(FW_OUT)/m4f-noauth/loop.o: firmware/src/loop.c $(FW_HDR) $(B)/gen/.stamp
	@mkdir -p $(@D)
	$(CROSS_CC) $(FW_CROSS_CFLAGS) -DADSE_LOOP_AUTH=0 -c $< -o $@
$(eval $(call fw_image,stm32f405-noauth,stm32f405,board clock,$(FW_OUT)/m4f-noauth/loop.o,96,link.ld))
$(eval $(call fw_image,stm32f405-replay,stm32f405,replay_main clock usart,$(FW_REPLAY_OBJS),96,link_replay.ld))

FW_ELFS := $(foreach b,$(FW_BOARDS),$(FW_OUT)/$(b)/adse-$(b).elf)
FW_QEMU_ELF := $(FW_OUT)/qemu-mps2-an386/adse-qemu-mps2-an386.elf

# ---------------------------------------------------------------- host side
FW_HOST_SRC := firmware/src/loop.c firmware/src/replay_hal.c firmware/src/replay_auth.c
FW_HOST_CFLAGS := $(HOST_CFLAGS) $(FW_INC)
$(FW_OUT)/host/replay_host: firmware/replay/replay_host.c $(FW_HOST_SRC) $(FW_HDR) \
        $(B)/host/libadse.a $(B)/host/libadse_codec.a
	@mkdir -p $(@D)
	$(CC) $(FW_HOST_CFLAGS) firmware/replay/replay_host.c $(FW_HOST_SRC) \
	    $(B)/host/libadse_codec.a $(B)/host/libadse.a -lm -o $@

firmware: $(FW_ELFS) $(FW_OUT)/host/replay_host
.PHONY: firmware

# ---------------------------------------------------------------- on-target test
FW_T := $(FW_OUT)/test
$(FW_T)/make_stream: tests/target/make_stream.c $(B)/host/libadse_codec.a $(B)/host/libadse.a $(FW_HDR)
	@mkdir -p $(@D)
	$(CC) $(FW_HOST_CFLAGS) $< $(B)/host/libadse_codec.a $(B)/host/libadse.a -lm -o $@
# faults injected into a recorded stream (tests/scenario/test_faults.sh)
$(FW_T)/fault_stream: tests/target/fault_stream.c $(B)/host/libadse_codec.a $(B)/host/libadse.a $(FW_HDR)
	@mkdir -p $(@D)
	$(CC) $(FW_HOST_CFLAGS) $< $(B)/host/libadse_codec.a $(B)/host/libadse.a -lm -o $@
$(FW_T)/compare_replay: tests/target/compare_replay.c $(B)/host/libadse_codec.a $(FW_HDR) \
        tests/support/adse_test.h
	@mkdir -p $(@D)
	$(CC) $(FW_HOST_CFLAGS) -Itests/support $< $(B)/host/libadse_codec.a $(B)/host/libadse.a -lcmocka -lm -o $@
# A recorded paper-1 stream of agent 0 (one of the agents with the most
# neighbours: 4), 4 s simulated = 2000 ticks, through QEMU and the host runner.
FW_PAPER1 := $(FW_T)/paper1/replay_agent_0.adri
$(FW_PAPER1): $(B)/bin/host_sim
	@$(B)/bin/host_sim run --scenario paper-1 --duration 4 --record-agent 0 --out $(FW_T)/paper1 > /dev/null
# field-1's stream of agent 0, 4 s: 64-byte radio frames (codec/frame) at 50 Hz, camera noise,
# outliers, field of view, loss and own clocks, through the same images
FW_FIELD1 := $(FW_T)/field1/replay_agent_0.adri
$(FW_FIELD1): $(B)/bin/host_sim
	@$(B)/bin/host_sim run --scenario field-1 --duration 4 --record-agent 0 --out $(FW_T)/field1 > /dev/null
# The test programs run-tests.sh runs: wrappers with the paths baked in (rewritten every time:
# FW_STREAM may change between runs). An empty stream = the synthetic one of make_stream.
# $(call fw_target_test,test name,variable holding the QEMU command,image,stream)
define fw_target_test
$(FW_T)/$(1): tests/target/run_replay.sh $(3) $(FW_OUT)/host/replay_host $(FW_T)/make_stream $(FW_T)/compare_replay \
        $(4) fw-force
	@printf '#!/bin/sh\nexec sh %s "%s" %s %s %s %s %s %s\n' tests/target/run_replay.sh "$$($(2))" \
	    $(3) $(FW_OUT)/host/replay_host $(FW_T)/make_stream $(FW_T)/compare_replay $(FW_T)/run-$(1) "$(4)" > $$@
	@chmod +x $$@
FW_TARGET_TESTS += $(FW_T)/$(1)
endef
FW_STM32_ELF := $(FW_OUT)/stm32f405-replay/adse-stm32f405-replay.elf
$(eval $(call fw_target_test,target_replay,FW_QEMU,$(FW_QEMU_ELF),$(FW_STREAM)))
$(eval $(call fw_target_test,target_paper1,FW_QEMU,$(FW_QEMU_ELF),$(FW_PAPER1)))
$(eval $(call fw_target_test,target_field1,FW_QEMU,$(FW_QEMU_ELF),$(FW_FIELD1)))
$(eval $(call fw_target_test,target_stm32_replay,FW_QEMU_STM32,$(FW_STM32_ELF),$(FW_STREAM)))
$(eval $(call fw_target_test,target_stm32_paper1,FW_QEMU_STM32,$(FW_STM32_ELF),$(FW_PAPER1)))
# Signed replays of the paper-1 stream (tests/target/run_signed.sh): signed == unsigned on the host
# and on the image, faults of the signed link dropped and counted by reason.
# $(call fw_signed_test,test name,variable holding the QEMU command,image)
define fw_signed_test
$(FW_T)/$(1): tests/target/run_signed.sh $(3) $(FW_OUT)/host/replay_host $(FW_T)/fault_stream $(FW_PAPER1) fw-force
	@printf '#!/bin/sh\nexec sh %s "%s" %s %s %s %s %s\n' tests/target/run_signed.sh "$$($(2))" \
	    $(3) $(FW_OUT)/host/replay_host $(FW_T)/fault_stream $(FW_T)/run-$(1) $(FW_PAPER1) > $$@
	@chmod +x $$@
FW_TARGET_TESTS += $(FW_T)/$(1)
endef
$(eval $(call fw_signed_test,target_signed_paper1,FW_QEMU,$(FW_QEMU_ELF)))
$(eval $(call fw_signed_test,target_stm32_signed_paper1,FW_QEMU_STM32,$(FW_STM32_ELF)))
test-target: $(FW_TARGET_TESTS)
	@sh scripts/run-tests.sh target $(FW_TARGET_TESTS)
.PHONY: test-target fw-force
fw-force:
TEST_EXTRA += test-target

# ---------------------------------------------------------------- report
FW_STREAM ?=
FW_REPORT_QEMU = $(FW_QEMU) -icount shift=0,sleep=off -kernel $(FW_QEMU_ELF)
FW_REPORT_QEMU_STM32 = $(FW_QEMU_STM32) -icount shift=0,sleep=off -kernel $(FW_STM32_ELF)
firmware-report: firmware $(FW_T)/make_stream $(FW_PAPER1) $(FW_FIELD1)
	@mkdir -p $(FW_OUT)/report
	@if [ -n "$(FW_STREAM)" ]; then cp "$(FW_STREAM)" $(FW_OUT)/report/in.adri; \
	 else cp $(FW_PAPER1) $(FW_OUT)/report/in.adri; echo "== stream: paper-1, agent 0 (4 neighbours), 4 s"; fi
	@r=$(FW_OUT)/report; for a in :"" -signed:signed; do \
	    $(FW_REPORT_QEMU) -append "$$r/in.adri $$r/out$${a%%:*}.adro $${a#*:}" > $$r/qemu$${a%%:*}.txt 2>&1 && \
	    $(FW_REPORT_QEMU_STM32) -append "$$r/in.adri $$r/out-stm32$${a%%:*}.adro $${a#*:}" \
	        > $$r/qemu-stm32$${a%%:*}.txt 2>&1 && \
	    $(FW_REPORT_QEMU) -append "$(FW_FIELD1) $$r/out-radio$${a%%:*}.adro $${a#*:}" > $$r/qemu-radio$${a%%:*}.txt 2>&1 || \
	    { echo "firmware-report: a QEMU run failed ($$r/qemu*$${a%%:*}.txt)"; exit 1; }; \
	done
	@$(PYTHON) firmware/tools/size_report.py $(FW_OUT)/stm32f405/adse-stm32f405.map \
	    $(FW_OUT)/stm32f405-noauth/adse-stm32f405-noauth.map \
	    $(FW_OUT)/qemu-mps2-an386/adse-qemu-mps2-an386.map $(FW_OUT)/stm32f405-replay/adse-stm32f405-replay.map
	@$(PYTHON) firmware/tools/stack_report.py $(FW_STACK_ARGS) --json $(FW_OUT)/report/stack.json
	@$(PYTHON) firmware/tools/stack_report.py $(FW_STACK_ARGS_NOAUTH) --json $(FW_OUT)/report/stack-noauth.json
	@for m in mps2-an386:qemu mps2-an386,signed:qemu-signed netduinoplus2:qemu-stm32 \
	    netduinoplus2,signed:qemu-stm32-signed; do \
	    echo "== instructions per tick (QEMU $${m%%:*}, -icount shift=0; firmware/README.md)"; \
	    grep -E 'clock|ticks|steps_|rx_|tx_|signing|calib|insn|stack_hwm' $(FW_OUT)/report/$${m#*:}.txt | \
	    sed 's/^adse-fw: /  /'; done
	@$(PYTHON) firmware/tools/size_report.py --summary $(FW_OUT)/stm32f405/adse-stm32f405.map \
	    --noauth-map $(FW_OUT)/stm32f405-noauth/adse-stm32f405-noauth.map \
	    --qemu $(FW_OUT)/report/qemu.txt --qemu-stm32 $(FW_OUT)/report/qemu-stm32.txt \
	    --qemu-signed $(FW_OUT)/report/qemu-signed.txt --qemu-stm32-signed $(FW_OUT)/report/qemu-stm32-signed.txt \
	    --qemu-radio $(FW_OUT)/report/qemu-radio.txt --qemu-radio-signed $(FW_OUT)/report/qemu-radio-signed.txt \
	    --stack $(FW_OUT)/report/stack.json --stack-noauth $(FW_OUT)/report/stack-noauth.json
ifeq ($(NBR)-$(AGENTS),6-8)
	@echo "== the same budget for a 16-neighbour build (ADSE_MAX_NEIGHBORS 16: make NBR=16 firmware-report)"
	@$(MAKE) --no-print-directory NBR=16 firmware-report > $(FW_OUT)/report/nbr16.txt 2>&1 || \
	    { echo "firmware-report: the 16-neighbour build failed ($(FW_OUT)/report/nbr16.txt)"; exit 1; }
	@sed -n '/^== budget/,/^  (OVER/p' $(FW_OUT)/report/nbr16.txt
endif
.PHONY: firmware-report
FW_STACK_ARGS = --elf $(FW_OUT)/stm32f405/adse-stm32f405.elf --su-dir $(B)/m4f/lib --su-dir $(FW_OUT)/m4f \
    --su-dir $(B)/m4f/codec --root adse_loop_tick
FW_STACK_ARGS_NOAUTH = --elf $(FW_OUT)/stm32f405-noauth/adse-stm32f405-noauth.elf --su-dir $(B)/m4f/lib \
    --su-dir $(FW_OUT)/m4f-noauth --su-dir $(B)/m4f/codec --root adse_loop_tick
