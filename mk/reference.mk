# The performance shortcuts (src/config.h: shadow cache, eye-ray bundles,
# cone split, star polygons, plain lights, leaf blocks) may save work but
# never change a primitive's hit: build the CLI once with all of them off
# (-DWHITTED_NO_SHORTCUTS) and compare renders bit for bit, and the ray
# counts of --stats, on every standard SPD scene (SPD mode and normal
# shading) and the built-in scenes.  They may change the order in which
# primitives are tested, and where a ray meets two primitives at exactly
# the same t the first found is kept (src/config.h): at 256x256 gears and
# rings have such rays, at the 128x96 here no scene has one.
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

# Each shortcut alone off, against the default in the same way (SPD scenes,
# both modes, 128x96), so that one shortcut's error cannot hide behind
# another's: a CLI per switch in $(B)/shortcut_NAME (about 25 s of build
# each on this machine).  In `make test`, not in the compilers' C suite.
REF_SWITCHES := SHADOW_CACHE EYE_BUNDLES CONE_SPLIT STAR_POLYGONS PLAIN_LIGHTS LEAF_BLOCKS
REF_ONE := $(foreach v,$(REF_SWITCHES),$(B)/shortcut_$(v)/whitted)
$(B)/shortcut_%/whitted: $(CORE_SRC) $(TOOLS_LIB_SRC) tools/whitted.c include/whitted.h $(wildcard src/*.h)
	$(MAKE) --no-print-directory B=$(B)/shortcut_$* CFLAGS="$(CFLAGS) -DWHITTED_$*=0" $(B)/shortcut_$*/whitted

test: test-shortcuts
test-shortcuts: $(CLI) $(REF_ONE)
	@echo "== each shortcut of src/config.h alone off changes no pixel and no ray count"
	@set -e; for s in $(REF_SCENES); do for m in --spd ""; do \
	  $(CLI) render $(SCENES_DIR)/spd/$$s.nff $$m -W 128 -H 96 -q --stats -o $(B)/sc_fast_$$s.pfm \
	    | grep -E '$(REF_COUNTS)' > $(B)/sc_fast_$$s.counts; \
	  for v in $(REF_SWITCHES); do \
	    $(B)/shortcut_$$v/whitted render $(SCENES_DIR)/spd/$$s.nff $$m -W 128 -H 96 -q --stats -o $(B)/sc_one_$$s.pfm \
	      | grep -E '$(REF_COUNTS)' > $(B)/sc_one_$$s.counts; \
	    cmp -s $(B)/sc_fast_$$s.pfm $(B)/sc_one_$$s.pfm || { echo "$$s $$m: WHITTED_$$v=0 changes pixels"; exit 1; }; \
	    diff $(B)/sc_fast_$$s.counts $(B)/sc_one_$$s.counts || { echo "$$s $$m: WHITTED_$$v=0 changes ray counts"; exit 1; }; \
	    test -s $(B)/sc_one_$$s.counts; done; done; done
.PHONY: test-shortcuts
