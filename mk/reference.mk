# The performance shortcuts (src/config.h: shadow cache, eye-ray bundles,
# cone split, star polygons, leaf blocks) may save work
# but never change a pixel or a ray count: build the CLI once with all of
# them off (-DWHITTED_NO_SHORTCUTS) and compare renders bit for bit,
# and the ray counts of --stats, on every standard SPD scene (SPD mode and
# normal shading) and the built-in scenes.
REF_B := $(B)/reference
REF_SCENES := balls gears mount rings teapot tetra tree
REF_COUNTS := ^(eye_rays|eye_hits|reflection_rays|refraction_rays|shadow_rays|max_stack)
$(REF_B)/whitted: $(CORE_SRC) $(TOOLS_LIB_SRC) tools/whitted.c include/whitted.h $(wildcard src/*.h)
	$(MAKE) --no-print-directory B=$(REF_B) CFLAGS="$(CFLAGS) -DWHITTED_NO_SHORTCUTS" $(REF_B)/whitted

test: test-reference
test-reference: $(CLI) $(REF_B)/whitted
	@echo "== the shortcuts of src/config.h change no pixel and no ray count"
	@set -e; for s in $(REF_SCENES); do for m in --spd ""; do \
	  $(CLI) render $(SCENES_DIR)/spd/$$s.nff $$m -W 128 -H 96 -q --stats -o $(B)/fast_$$s.pfm \
	    | grep -E '$(REF_COUNTS)' > $(B)/fast_$$s.counts; \
	  $(REF_B)/whitted render $(SCENES_DIR)/spd/$$s.nff $$m -W 128 -H 96 -q --stats -o $(B)/ref_$$s.pfm \
	    | grep -E '$(REF_COUNTS)' > $(B)/ref_$$s.counts; \
	  cmp $(B)/fast_$$s.pfm $(B)/ref_$$s.pfm; \
	  diff $(B)/fast_$$s.counts $(B)/ref_$$s.counts || { echo "$$s $$m: ray counts differ"; exit 1; }; \
	  test -s $(B)/ref_$$s.counts; done; done
	@set -e; for s in default lights mirrors; do \
	  $(CLI) render --scene $$s -W 96 -H 72 -q -o $(B)/fast_$$s.pfm; \
	  $(REF_B)/whitted render --scene $$s -W 96 -H 72 -q -o $(B)/ref_$$s.pfm; \
	  cmp $(B)/fast_$$s.pfm $(B)/ref_$$s.pfm; done
.PHONY: test-reference
