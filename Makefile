# adse - top-level build. GNU Make; everything out of tree in build/.
#
#   make            host build (library, host_sim, agents)
#   make test       every test: unit (float, double, sanitizers), host, scenario, on-target
#   make check      cppcheck, clang-tidy, lib include/allocation gate, Cortex-M4F lib build, and
#                   mk/check.mk: format, include graph, function/file size, clang-tidy beyond lib
#   make run        the main job: paper scenarios, results and plots in out/
#   make bench      benchmarks (printed figures)
#   make firmware   firmware images under build/firmware/<board>/
#   make install    the seam headers, libadse.a, adse.pc under $(DESTDIR)$(PREFIX)

.DEFAULT_GOAL := all
SHELL := /bin/sh
.SUFFIXES:
.DELETE_ON_ERROR:

# The build's maxima (lib/include/adse/config.h): neighbours per agent and host_sim's team.
# Another size builds out of its own tree: make NBR=16 (build/nbr16-agents8/).
NBR     ?= 6
AGENTS  ?= 8
ifeq ($(NBR)-$(AGENTS),6-8)
B       ?= build
else
B       ?= build/nbr$(NBR)-agents$(AGENTS)
endif
CFG_DEFS := -DADSE_MAX_NEIGHBORS=$(NBR) -DADSE_MAX_AGENTS=$(AGENTS)
PREFIX  ?= /usr/local
DESTDIR ?=
PYTHON  ?= /usr/bin/python3
CC      ?= cc
ifeq ($(origin CC),default)
CC      := cc
endif
CROSS_CC := arm-none-eabi-gcc
CROSS_AR := arm-none-eabi-ar
CROSS_SIZE := arm-none-eabi-size
AR      ?= ar

VERSION := 0.1.0

WARN := -std=c99 -pedantic -Wall -Wextra -Werror -Wdouble-promotion -Wconversion -Wshadow \
        -Wundef -Wcast-align -Wmissing-prototypes -Wstrict-prototypes -Wvla
OPT  ?= -O2
HOST_CFLAGS := $(WARN) $(OPT) -g -fno-fast-math $(CFG_DEFS) -Ilib/include -I$(B)/gen
CROSS_ARCH := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
# -fno-math-errno: sqrtf becomes the M4F's vsqrt.f32 instead of a call to newlib's wrapper
# (which only adds an errno store for negative arguments; adse never reads errno). It changes
# no result: vsqrt is IEEE correctly rounded, as is the libm sqrtf it replaces.
CROSS_CFLAGS := $(WARN) -Os -g -ffunction-sections -fdata-sections -fstack-usage -fno-math-errno $(CROSS_ARCH) \
                $(CFG_DEFS) -Ilib/include

DEPS_STAMP := $(B)/.deps-ok

# ---------------------------------------------------------------- dependencies
# Installs missing Debian packages (as root) or prints the exact command.
$(DEPS_STAMP): scripts/install-deps.sh
	@mkdir -p $(B)
	@sh scripts/install-deps.sh
	@touch $@
deps: $(DEPS_STAMP)
.PHONY: deps

# ---------------------------------------------------------------- lib
LIB_SRC := $(sort $(wildcard lib/src/*.c))
LIB_HDR := $(sort $(wildcard lib/include/adse/*.h))
# lib/src/*.h are internal to lib (phases of the step, the random stream)
LIB_INT_HDR := $(sort $(wildcard lib/src/*.h))

# $(call lib_rules,variant,cflags)
define lib_rules
$(B)/$(1)/lib/%.o: lib/src/%.c $(LIB_HDR) $(LIB_INT_HDR) | $(DEPS_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $(2) -c $$< -o $$@
$(B)/$(1)/libadse.a: $(patsubst lib/src/%.c,$(B)/$(1)/lib/%.o,$(LIB_SRC))
	@rm -f $$@
	$$(AR) rcs $$@ $$^
endef

TEST_DEFS := -DADSE_TEST_ASSERT=1
SAN := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
$(eval $(call lib_rules,host,$(HOST_CFLAGS)))
$(eval $(call lib_rules,test-float,$(HOST_CFLAGS) $(TEST_DEFS)))
$(eval $(call lib_rules,test-double,$(HOST_CFLAGS) $(TEST_DEFS) -DADSE_REAL_DOUBLE=1))
$(eval $(call lib_rules,test-asan,$(HOST_CFLAGS) $(TEST_DEFS) $(SAN) -O1))

# Cortex-M4F cross build of lib into its own archive.
$(B)/m4f/lib/%.o: lib/src/%.c $(LIB_HDR) $(LIB_INT_HDR)
	@mkdir -p $(@D)
	$(CROSS_CC) $(CROSS_CFLAGS) -c $< -o $@
$(B)/m4f/libadse.a: $(patsubst lib/src/%.c,$(B)/m4f/lib/%.o,$(LIB_SRC))
	@rm -f $@
	$(CROSS_AR) rcs $@ $^

lib: $(B)/host/libadse.a
lib-m4f: $(B)/m4f/libadse.a
	@echo "== Cortex-M4F libadse.a size (text data bss per object) =="
	@$(CROSS_SIZE) -t $(B)/m4f/libadse.a | tail -n +1
.PHONY: lib lib-m4f

# ---------------------------------------------------------------- unit tests (cmocka)
UNIT_SRC := $(sort $(wildcard tests/unit/test_*.c))
UNIT_NAMES := $(patsubst tests/unit/%.c,%,$(UNIT_SRC))
TEST_LIBS := -lcmocka -lm

# tests/support/: adse_test.h (header only) and the kinematic team harness team.c, linked into every unit test
TEST_SUPPORT_SRC := $(sort $(wildcard tests/support/*.c))
TEST_SUPPORT_HDR := $(sort $(wildcard tests/support/*.h))

# $(call unit_rules,variant,cflags)
define unit_rules
$(B)/$(1)/support/%.o: tests/support/%.c $(TEST_SUPPORT_HDR) $(LIB_HDR)
	@mkdir -p $$(@D)
	$$(CC) $(2) -Itests/support -c $$< -o $$@
$(B)/$(1)/tests/%: tests/unit/%.c $(patsubst tests/support/%.c,$(B)/$(1)/support/%.o,$(TEST_SUPPORT_SRC)) \
        $(B)/$(1)/libadse.a $(TEST_SUPPORT_HDR) $(LIB_HDR)
	@mkdir -p $$(@D)
	$$(CC) $(2) -Itests/support $$< $(patsubst tests/support/%.c,$(B)/$(1)/support/%.o,$(TEST_SUPPORT_SRC)) \
	    $(B)/$(1)/libadse.a $(TEST_LIBS) -o $$@
UNIT_BINS_$(1) := $(addprefix $(B)/$(1)/tests/,$(UNIT_NAMES))
endef
$(eval $(call unit_rules,test-float,$(HOST_CFLAGS) $(TEST_DEFS)))
$(eval $(call unit_rules,test-double,$(HOST_CFLAGS) $(TEST_DEFS) -DADSE_REAL_DOUBLE=1))
$(eval $(call unit_rules,test-asan,$(HOST_CFLAGS) $(TEST_DEFS) $(SAN) -O1))

test-unit: $(UNIT_BINS_test-float) $(UNIT_BINS_test-double) $(UNIT_BINS_test-asan)
	@sh scripts/run-tests.sh unit $^
.PHONY: test-unit

include mk/codec.mk
-include $(filter-out mk/codec.mk,$(sort $(wildcard mk/*.mk)))

# ---------------------------------------------------------------- aggregate
all: lib $(ALL_EXTRA)
# One result file per `make test`; the summary prints the closing line and fails on any failure.
test: $(DEPS_STAMP)
	@rm -f $(B)/test-results
	@$(MAKE) --no-print-directory -k test-all; rc=$$?; sh scripts/run-tests.sh summary $$rc && exit $$rc
test-all: test-unit $(TEST_EXTRA)
.PHONY: test-all
check: $(DEPS_STAMP) check-lib lib-m4f $(CHECK_EXTRA)
.PHONY: all test check

# ---------------------------------------------------------------- check
check-lib: $(DEPS_STAMP) $(B)/host/libadse.a $(B)/m4f/libadse.a
	@sh scripts/check-lib.sh $(B)
.PHONY: check-lib

# ---------------------------------------------------------------- install
# The public surface: the seam headers (those of them that exist) and what they include, found by
# the compiler (-MM), so the set follows the includes; every other lib header is internal.
INSTALL_SEAM = $(wildcard $(addprefix lib/include/adse/,config.h status.h params.h agent.h msg.h rigidity.h))
INSTALL_HDR_CMD = $(CC) -MM -Ilib/include -x c $(INSTALL_SEAM) | tr ' \\' '\n\n' | grep '^lib/include/adse/' | sort -u
install: $(B)/host/libadse.a
	install -d $(DESTDIR)$(PREFIX)/include/adse $(DESTDIR)$(PREFIX)/lib/pkgconfig
	hdr=$$($(INSTALL_HDR_CMD)) && [ -n "$$hdr" ] && install -m 644 $$hdr $(DESTDIR)$(PREFIX)/include/adse/
	install -m 644 $(B)/host/libadse.a $(DESTDIR)$(PREFIX)/lib/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' lib/adse.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/adse.pc
.PHONY: install

clean:
	rm -rf $(B)
.PHONY: clean
