# Structure gates of `make check` (besides check-lib in the Makefile and check-lcm-types in lcm.mk):
#   check-format    every project C file as .clang-format says (scripts/check-format.sh)
CHECK_EXTRA += check-format

check-format: $(DEPS_STAMP)
	@sh scripts/check-format.sh
.PHONY: check-format
