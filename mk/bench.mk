# bench.mk -- `make bench`: the benchmark against Tachyon, POV-Ray and
# Embree (tools/bench/, report in docs/benchmarks.md).  Not part of `make
# test` or CI: it takes minutes and its numbers depend on the machine.
# BENCH_ARGS passes options to tools/bench/bench.py (e.g. --quick).

# Embree is optional: without its header the kernel bench measures only us.
BENCH_EMBREE := $(shell test -f /usr/include/embree3/rtcore.h && echo 1)
BENCH_ARGS ?=

$(B)/bench:
	mkdir -p $@

$(B)/bench/kernel_bench: tools/bench/kernel_bench.c $(INTERNAL_A) include/whitted.h $(wildcard src/*.h) | $(B)/bench
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -Isrc $(if $(BENCH_EMBREE),-DWITH_EMBREE) $< -o $@ $(INTERNAL_A) $(if $(BENCH_EMBREE),-lembree3) -lm $(LDLIBS)

# Build time, trace speed and bytes against the primitive count (tools/bench/scale.py).
$(B)/bench/scale_bench: tools/bench/scale_bench.c $(STATIC) $(TOOLS_LIB_OBJ) include/whitted.h tools/whitted_tools.h $(wildcard src/*.h) | $(B)/bench
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -Itools -Isrc $(if $(BENCH_EMBREE),-DWITH_EMBREE) $< -o $@ $(TOOLS_LIB_OBJ) $(STATIC) $(if $(BENCH_EMBREE),-lembree3) $(PNG_LIBS) $(ASSIMP_LIBS) -lpthread -lm $(LDLIBS)

.PHONY: bench-tools
bench-tools: all $(B)/bench/kernel_bench $(B)/bench/scale_bench

# The script installs missing peers first, then builds bench-tools itself
# (so kernel_bench is compiled against Embree if it was just installed).
# SCALE_ARGS passes options to tools/bench/scale.py (e.g. --max 1e7; the
# whole-process runs of our CLI, Tachyon and POV-Ray stop at --peers-max,
# default 1e6, or are skipped with --no-peers).
SCALE_ARGS ?=
bench: all
	python3 tools/bench/bench.py --build-dir $(B) --make '$(MAKE)' $(BENCH_ARGS)
	$(MAKE) --no-print-directory $(B)/bench/scale_bench
	python3 tools/bench/scale.py --build-dir $(B) $(SCALE_ARGS)

# The mesh row (issue 17): an indexed 1M-triangle mesh, ours against
# Embree, through the public API only.
$(B)/bench/mesh_bench: tools/bench/mesh_bench.c $(STATIC) include/whitted.h | $(B)/bench
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) $(if $(BENCH_EMBREE),-DWITH_EMBREE) $< -o $@ $(STATIC) $(if $(BENCH_EMBREE),-lembree3) -lm $(LDLIBS)
bench-tools: $(B)/bench/mesh_bench

# NFF parse speed against `cat` (issue 19): a generated 1M-triangle file.
$(B)/bench/parse_bench: tools/bench/parse_bench.c $(STATIC) $(TOOLS_LIB_OBJ) include/whitted.h tools/whitted_tools.h | $(B)/bench
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -Itools $< -o $@ $(TOOLS_LIB_OBJ) $(STATIC) $(PNG_LIBS) $(ASSIMP_LIBS) -lpthread -lm $(LDLIBS)
bench-tools: $(B)/bench/parse_bench
