# mk/docs.mk -- generated reports must say what their tools print now.
#   make check-docs   reruns the tools behind docs/stability.md (make
#                     stability) and the ray-count table of docs/spd.md
#                     (tools/spd_table.sh) into $(B)/docs-check and fails,
#                     showing the difference, when a table row differs.
# Times are not compared: spd.md's parse, build and trace columns are
# blanked on both sides first.  CI runs it (.ci/run), so a change that
# moves a number these reports print must regenerate them.
DOCS_CHECK := $(B)/docs-check
SPD_SCENE_DIR := $(SCENES_DIR)/spd
# Rows of spd.md's main table (19 '|'-separated fields), times blanked.
SPD_ROWS = awk -F'|' 'NF == 19 && $$2 ~ /^ [a-z]+ $$/ && $$3 ~ /^ [0-9]+ $$/ { $$5 = $$6 = $$7 = ""; print }' OFS='|'

.PHONY: check-docs
# The tool by its path: mk/stability.mk, which names it STAB_TOOL, is read
# after this file, and a prerequisite is expanded when it is read.
check-docs: all $(B)/stability/stability
	@rm -rf $(DOCS_CHECK) && mkdir -p $(DOCS_CHECK)/stability
	@echo "== docs/stability.md: its tables as tools/stability prints them now"
	@WHITTED_SCENES=$(SCENES_DIR) $(STAB_TOOL) $(DOCS_CHECK)/stability.md $(DOCS_CHECK)/stability >/dev/null
	@grep '^|' docs/stability.md > $(DOCS_CHECK)/stability.doc
	@grep '^|' $(DOCS_CHECK)/stability.md > $(DOCS_CHECK)/stability.now
	@diff $(DOCS_CHECK)/stability.doc $(DOCS_CHECK)/stability.now || \
	  { echo "docs/stability.md is stale: run make stability and commit it"; exit 1; }
	@echo "== docs/spd.md: its count table as tools/spd_table.sh prints it now (times aside)"
	@WHITTED=$(CLI) PNG_DIR=$(DOCS_CHECK)/spd sh tools/spd_table.sh $(SPD_SCENE_DIR) > $(DOCS_CHECK)/spd.md
	@$(SPD_ROWS) docs/spd.md > $(DOCS_CHECK)/spd.doc
	@$(SPD_ROWS) $(DOCS_CHECK)/spd.md > $(DOCS_CHECK)/spd.now
	@test -s $(DOCS_CHECK)/spd.now
	@diff $(DOCS_CHECK)/spd.doc $(DOCS_CHECK)/spd.now || \
	  { echo "docs/spd.md's table is stale: rerun tools/spd_table.sh (see docs/spd.md) and commit it"; exit 1; }
