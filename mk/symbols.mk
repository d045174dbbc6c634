# symbols.mk -- `make test-symbols` (part of `make test`): the global
# symbols of libwhitted.a and libwhitted.so are exactly the functions that
# include/whitted.h declares, and libwhitted_tools.so's exactly those of
# tools/whitted_tools.h.  An internal name that leaks (a missing `static`,
# a symbol that is not hidden) or a declared function that is not exported
# fails it.  The declared names come from the preprocessed header (macros
# such as rt_scene_init are not functions).
header_fns = $(CC) -E -P -Iinclude $(1) | grep -oE '\b$(2)[a-z0-9_]+[[:space:]]*\(' | sed 's/[[:space:]]*($$//' | sort -u
nm_static = nm -g --defined-only $(1) | awk 'NF == 3 {print $$3}' | sort
nm_shared = nm -D --defined-only $(1) | awk '$$2 != "A" {sub(/@.*/, "", $$3); print $$3}' | sort

.PHONY: test-symbols
test: test-symbols
test-symbols: $(STATIC) $(SHARED) $(TOOLS_SHARED)
	@echo "== global symbols of libwhitted.a, libwhitted.so (rt_*) and libwhitted_tools.so (wt_*) are exactly their headers' functions"
	@$(call header_fns,include/whitted.h,rt_) > $(B)/symbols.header
	@test -s $(B)/symbols.header
	@$(call nm_static,$(STATIC)) > $(B)/symbols.static
	@$(call nm_shared,$(SHARED)) > $(B)/symbols.shared
	@diff -u $(B)/symbols.header $(B)/symbols.static || { echo "libwhitted.a: globals differ from whitted.h (+ = exported, not declared)"; exit 1; }
	@diff -u $(B)/symbols.header $(B)/symbols.shared || { echo "libwhitted.so: globals differ from whitted.h (+ = exported, not declared)"; exit 1; }
	@$(call header_fns,tools/whitted_tools.h,wt_) > $(B)/symbols.tools_header
	@$(call nm_shared,$(TOOLS_SHARED)) > $(B)/symbols.tools_shared
	@diff -u $(B)/symbols.tools_header $(B)/symbols.tools_shared || { echo "libwhitted_tools.so: globals differ from whitted_tools.h"; exit 1; }
