# mk/stability.mk -- issue 7, stability where methods fail.
#   make stability   runs the matrix tool and writes docs/stability.md and
#                    the failure pictures in docs/stability/
# The experiments (tools/stability/*.c but the tool's main) form a small
# static library that tests/check_stability.c links as well, so the test
# asserts exactly what the report prints.
STAB_LIB_SRC := $(filter-out tools/stability/stability.c,$(wildcard tools/stability/*.c))
STAB_LIB_OBJ := $(patsubst tools/stability/%.c,$(B)/stability/%.o,$(STAB_LIB_SRC))
STAB_LIB := $(B)/stability/libstab.a
STAB_TOOL := $(B)/stability/stability

.PHONY: stability
$(B)/stability:
	mkdir -p $@
$(B)/stability/%.o: tools/stability/%.c $(wildcard tools/stability/*.h) tools/whitted_tools.h include/whitted.h $(wildcard src/*.h) | $(B)/stability $(NEED_PNG)
	$(CC) $(ALL_CFLAGS) $(PNG_CFLAGS) -Isrc -Itools -c $< -o $@
$(STAB_LIB): $(STAB_LIB_OBJ)
	rm -f $@ && ar rcs $@ $^
$(STAB_TOOL): $(B)/stability/stability.o $(STAB_LIB) $(TOOLS_LIB_OBJ) $(INTERNAL_A)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(STAB_LIB) $(TOOLS_LIB_OBJ) $(INTERNAL_A) $(PNG_LIBS) $(ASSIMP_LIBS) -lpthread -lm $(LDLIBS)

# An explicit rule wins over the Makefile's static_% pattern: the test
# needs the experiments library too.
$(B)/tests/static_stability: $(B)/tests/check_stability.o $(STAB_LIB) $(INTERNAL_A) $(TOOLS_LIB_OBJ)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(STAB_LIB) $(TOOLS_LIB_OBJ) $(INTERNAL_A) $(TEST_LIBS)

stability: all $(STAB_TOOL)
	mkdir -p docs/stability
	WHITTED_SCENES=$(SCENES_DIR) $(STAB_TOOL) docs/stability.md docs/stability
