# The SSE box test and its scalar fallback must give the same images: build
# the scalar library once (-DWHITTED_SCALAR) and compare renders bit for bit.
SCALAR_B := $(B)/scalar
$(SCALAR_B)/whitted: $(CORE_SRC) $(TOOLS_LIB_SRC) tools/whitted.c include/whitted.h $(wildcard src/*.h)
	$(MAKE) --no-print-directory B=$(SCALAR_B) CFLAGS="$(CFLAGS) -DWHITTED_SCALAR" $(SCALAR_B)/whitted

test: test-scalar
test-scalar: $(CLI) $(SCALAR_B)/whitted
	@echo "== scalar and SSE traversal give identical images"
	@set -e; for s in balls1 rings1 gears1 tree1 mount1; do \
	  $(CLI) render $(SCENES_DIR)/spd/sizes/$$s.nff --spd -W 64 -H 64 -q -o $(B)/simd_$$s.pfm; \
	  $(SCALAR_B)/whitted render $(SCENES_DIR)/spd/sizes/$$s.nff --spd -W 64 -H 64 -q -o $(B)/scalar_$$s.pfm; \
	  cmp $(B)/simd_$$s.pfm $(B)/scalar_$$s.pfm; done
	@$(CLI) render --scene default -W 64 -H 48 -q -o $(B)/simd_default.pfm
	@$(SCALAR_B)/whitted render --scene default -W 64 -H 48 -q -o $(B)/scalar_default.pfm
	@cmp $(B)/simd_default.pfm $(B)/scalar_default.pfm
.PHONY: test-scalar
