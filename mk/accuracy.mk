# accuracy.mk -- the speed-against-accuracy study (issue 6).
#   make accuracy   builds $(B)/accuracy (tools/accuracy/*.c on the static
#                   library), writes docs/accuracy/*.csv and the charts
#                   (python3 + matplotlib, installed with pip if missing)
# ACC_REPS sets the repeats whose median time is reported.
ACC_SRC := $(wildcard tools/accuracy/*.c)
ACC_OBJ := $(patsubst tools/accuracy/%.c,$(B)/accuracy-obj/%.o,$(ACC_SRC))
ACC_TOOL := $(B)/accuracy
ACC_DIR := docs/accuracy
ACC_REPS ?= 5
ACC_TABLES := soft profile precision aa fresnel fresnel-cost depth cutoff lens glossy texfilter
ACC_CSV := $(addprefix $(ACC_DIR)/,$(addsuffix .csv,$(ACC_TABLES)))

.PHONY: accuracy accuracy-tool accuracy-plots
accuracy: accuracy-plots
accuracy-tool: $(ACC_TOOL)

$(B)/accuracy-obj/%.o: tools/accuracy/%.c $(wildcard tools/accuracy/*.h) include/whitted.h $(wildcard src/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -Itools/accuracy -c $< -o $@
$(ACC_TOOL): $(ACC_OBJ) $(INTERNAL_A)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(ACC_OBJ) $(INTERNAL_A) -lm $(LDLIBS)

# The test compiles the references into itself (tools/accuracy/*.c).
$(B)/tests/check_accuracy.o: tools/accuracy/reference.c tools/accuracy/softscene.c $(wildcard tools/accuracy/*.h)

$(ACC_DIR)/%.csv: $(ACC_TOOL)
	@mkdir -p $(ACC_DIR)
	WHITTED_SCENES=$(SCENES_DIR) $(ACC_TOOL) --reps $(ACC_REPS) $* > $@.tmp && mv $@.tmp $@

accuracy-plots: $(ACC_CSV)
	@python3 -c 'import matplotlib' 2>/dev/null || python3 -m pip install --user -q matplotlib
	python3 tools/accuracy/plot.py $(ACC_DIR)
