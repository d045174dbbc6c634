# hardening.mk -- sanitizers, fuzzing, valgrind and ThreadSanitizer runs,
# and the CLI's atomic-output test.  Each builds in its own directory so it
# never mixes instrumented and plain objects:
#   make sanitize   unit suite and the fuzz corpus replay under ASan + UBSan
#                   (any report fails)
#   make tsan       tests/check_threads.c under ThreadSanitizer
#   make memcheck   the CLI under valgrind memcheck (errors or leaks fail)
#   make fuzz       each libFuzzer target for FUZZ_SECONDS (needs clang)
#   make test-cli   tests/cli_atomic.sh against $(CLI)
# The instrumentation goes through CC, so that every compile and link line
# (the fuzz and replay ones too, which take no CFLAGS) gets it.

HARD_CC ?= cc
# float-cast-overflow is not part of GCC's "undefined" group (it is of clang's).
SAN_FLAGS := -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all
ASAN_B ?= build-asan
TSAN_B ?= build-tsan
MEMCHECK_B ?= build-memcheck
FUZZ_B ?= build-fuzz
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := nff api

# Check forks per test; sanitizers slow tests down, so stretch its timeouts.
# LSan stays on: the core never allocates, so any leak is a tools or test bug.
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 CK_TIMEOUT_MULTIPLIER=10

.PHONY: sanitize tsan memcheck fuzz fuzz-build fuzz-replay test-cli test-units test-threads

# The unit programs of $(B) only: no python (an ASan library cannot be
# dlopen'ed into an uninstrumented python) and no nm checks (the plain
# `make test` does those).
# Runs them all, then fails if any failed (so one report hides no other).
test-units: all $(STATIC_TESTS) $(SHARED_TESTS)
	@failed=; for t in $(STATIC_TESTS) $(SHARED_TESTS); do \
	  echo "== $$t"; WHITTED_SCENES=$(SCENES_DIR) $(SAN_ENV) $$t || failed="$$failed $$t"; done; \
	  if [ -n "$$failed" ]; then echo "FAILED:$$failed"; exit 1; fi

sanitize:
	$(MAKE) --no-print-directory B=$(ASAN_B) CC="$(HARD_CC) $(SAN_FLAGS)" CFLAGS="-O1 -g" test-units
	$(MAKE) --no-print-directory REPLAY_B=$(ASAN_B)/replay fuzz-replay

# ---- ThreadSanitizer: only the threaded test matters, static and shared.
test-threads: all $(B)/tests/static_threads $(B)/tests/shared_threads
	@set -e; for t in $(B)/tests/static_threads $(B)/tests/shared_threads; do \
	  echo "== $$t"; WHITTED_SCENES=$(SCENES_DIR) TSAN_OPTIONS=halt_on_error=1:exitcode=66 \
	  CK_TIMEOUT_MULTIPLIER=10 $$t; done

tsan:
	$(MAKE) --no-print-directory B=$(TSAN_B) CC="$(HARD_CC) -fsanitize=thread" CFLAGS="-O1 -g" test-threads

# ---- valgrind memcheck over the CLI: a small SPD scene and the default.
VALGRIND := valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=definite,indirect \
  --errors-for-leak-kinds=definite,indirect --track-origins=yes
memcheck:
	$(MAKE) --no-print-directory B=$(MEMCHECK_B) CFLAGS="-O1 -g" all
	@mkdir -p $(MEMCHECK_B)/out
	$(VALGRIND) $(MEMCHECK_B)/whitted render $(SCENES_DIR)/spd/sizes/balls1.nff -W 64 -H 64 -q \
	  --threads 2 -o $(MEMCHECK_B)/out/balls1.png
	$(VALGRIND) $(MEMCHECK_B)/whitted render --scene default -W 160 -H 120 -q --threads 2 \
	  -o $(MEMCHECK_B)/out/default.ppm
	$(VALGRIND) $(MEMCHECK_B)/whitted render $(SCENES_DIR)/spd/sizes/balls1.nff -W 8 -H 8 -q -o /nonexistent/dir/x.png \
	  2>/dev/null; test $$? -eq 1
	$(VALGRIND) $(MEMCHECK_B)/whitted pick $(SCENES_DIR)/spd/sizes/balls1.nff 256 256
	@echo "memcheck: clean"

# ---- libFuzzer targets: the core sources compiled straight in, with
# ASan + UBSan.  New inputs go to $(FUZZ_B)/corpus-*, seeds are read from
# tools/fuzz/corpus/*; crashes land in $(FUZZ_B)/ as crash-*.
FUZZ_FLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L -O1 -g -fno-omit-frame-pointer \
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -Iinclude -Isrc
FUZZ_BINS := $(addprefix $(FUZZ_B)/fuzz_,$(FUZZ_TARGETS))

$(FUZZ_B)/fuzz_%: tools/fuzz/fuzz_%.c tools/fuzz/fuzz_util.h $(CORE_SRC) include/whitted.h $(wildcard src/*.h)
	@mkdir -p $(FUZZ_B)
	$(FUZZ_CC) $(FUZZ_FLAGS) -o $@ $< $(CORE_SRC) -lm

fuzz-build: $(FUZZ_BINS)

fuzz: fuzz-build
	@set -e; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_B)/corpus-$$t; dict=; \
	  if [ -f tools/fuzz/$$t.dict ]; then dict=-dict=tools/fuzz/$$t.dict; fi; \
	  echo "== fuzz_$$t for $(FUZZ_SECONDS) s"; \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  $(FUZZ_B)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix=$(FUZZ_B)/ -print_final_stats=1 $$dict \
	    $(FUZZ_B)/corpus-$$t tools/fuzz/corpus/$$t; \
	done

# Replays the committed corpus (seeds and regress_* crash inputs) through
# both targets with the sanitizers, without libFuzzer; part of `make
# sanitize`.  clang when present: the crash inputs were found with it, and
# one (regress_inf_origin_empty_slot) only reaches its bug with clang's
# floating-point code; any C compiler works otherwise.
REPLAY_B ?= build-replay
REPLAY_CC ?= $(shell command -v $(FUZZ_CC) >/dev/null 2>&1 && echo $(FUZZ_CC) || echo $(HARD_CC))
replay_flags := -std=c99 -D_POSIX_C_SOURCE=200809L -O1 -g $(SAN_FLAGS) -Iinclude -Isrc
$(REPLAY_B)/replay_%: tools/fuzz/fuzz_%.c tools/fuzz/replay.c tools/fuzz/fuzz_util.h $(CORE_SRC) include/whitted.h $(wildcard src/*.h)
	@mkdir -p $(REPLAY_B)
	$(REPLAY_CC) $(replay_flags) -o $@ $< tools/fuzz/replay.c $(CORE_SRC) -lm

fuzz-replay: $(addprefix $(REPLAY_B)/replay_,$(FUZZ_TARGETS))
	@set -e; for t in $(FUZZ_TARGETS); do echo "== replay fuzz_$$t"; \
	  $(SAN_ENV) $(REPLAY_B)/replay_$$t tools/fuzz/corpus/$$t; done

# ---- the CLI writes atomically and keeps the old file on any failure.
test-cli: all
	sh tests/cli_atomic.sh $(CURDIR)/$(CLI) $(SCENES_DIR)
