# compilers.mk -- the C suite built again with other compilers and flags,
# each in its own build directory, to hold the float contract (src/config.h,
# FLOAT_FLAGS in the Makefile) to what embedding projects use:
#   make test-gnu11   -std=gnu11 -O2 -march=native (GCC contracts a*b+c into
#                     FMAs by default outside ISO C modes), in build-gnu11
#   make test-clang   Debian clang (its default is -ffp-contract=on), in
#                     build-clang
# The C suite: every unit program (static and shared), the README example,
# the shortcut-free reference build and the scalar build compared bit for
# bit, and the exported symbols.  CI runs both (.ci/run).  Without
# -ffp-contract=off, test-gnu11 fails check_star, check_triangle4,
# check_sphere4 and check_traverse (`make test-gnu11 FLOAT_FLAGS=` shows it).
GNU11_B ?= build-gnu11
CLANG_B ?= build-clang
CLANG ?= clang
C_SUITE := test-units test-readme test-reference test-scalar test-symbols
.PHONY: test-c-suite test-gnu11 test-clang
test-c-suite: $(C_SUITE)

test-gnu11:
	$(MAKE) --no-print-directory B=$(GNU11_B) CFLAGS='-O2 -march=native -std=gnu11' test-c-suite

test-clang:
	@command -v $(CLANG) >/dev/null 2>&1 || { echo "test-clang: no $(CLANG) (Debian: apt-get install clang)"; exit 1; }
	$(MAKE) --no-print-directory B=$(CLANG_B) CC=$(CLANG) test-c-suite
