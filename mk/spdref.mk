# spdref.mk -- our SPD renders against the SPD's own reference pictures
# (scenes/spd-ref/): the sky is the file's b colour wherever either image
# shows sky, the silhouettes agree but for edges, and a lit patch of tree's
# ground is what the file's numbers give under each renderer's light rule
# (tools/spd_compare.py; docs/spd.md shows its tables).  Part of make test.
test: test-spd-ref
test-spd-ref: $(CLI)
	@echo "== SPD renders against the SPD's reference images (tools/spd_compare.py)"
	@python3 tools/spd_compare.py --check $(CURDIR)/$(CLI) $(SCENES_DIR) $(B)/spd_ref > $(B)/spd_ref.md
.PHONY: test-spd-ref
