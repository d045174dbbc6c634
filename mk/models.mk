# models.mk -- model files (issue 17, docs/formats.md).
#   make model-image   docs/images/model.png: the showcase OBJ that
#                      tools/models/showcase.py writes, rendered with the
#                      framing camera and the default rig
#   make test-no-assimp  (CI) the build without Assimp refuses models clearly
#   make test-readme-model (in make test): the README's model example
#                      (the ```c block after <!-- readme-model-example -->)
#                      compiles against the tools library and renders
#                      tests/models/cube.obj
.PHONY: model-image test-readme-model
model-image: all
	python3 tools/models/showcase.py $(B)/showcase.obj
	$(CLI) render $(B)/showcase.obj -W 800 -H 600 --spp 2 -q -o docs/images/model.png

test: test-readme-model
test-readme-model: $(STATIC) $(TOOLS_STATIC)
	@echo "== README model example (OBJ through the tools library) compiles and renders"
	@awk '/<!-- readme-model-example -->/ {on = 1; next} on && /^```c$$/ {grab = 1; next} grab && /^```$$/ {exit} grab' \
	  README.md > $(B)/readme_model.c
	@test -s $(B)/readme_model.c
	@$(CC) -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude -Itools $(B)/readme_model.c $(TOOLS_STATIC) $(STATIC) \
	  $(PNG_LIBS) $(ASSIMP_LIBS) -lpthread -lm -o $(B)/readme_model
	@if [ -n "$(ASSIMP_LIBS)" ]; then $(B)/readme_model tests/models/cube.obj $(B)/readme_model.png && test -s $(B)/readme_model.png; \
	  else echo "   (built without Assimp: compiled, not run)"; fi

# The build without Assimp still builds, and says why it reads no model
# (CI): the CLI, check_model's no-Assimp test, and `--help`.
.PHONY: test-no-assimp
test-no-assimp:
	$(MAKE) --no-print-directory B=build-noassimp ASSIMP_CFLAGS= ASSIMP_LIBS= all build-noassimp/tests/static_model
	build-noassimp/tests/static_model
	@build-noassimp/whitted render tests/models/cube.obj -q -W 8 -H 8 -o build-noassimp/x.png 2> build-noassimp/model.err; \
	  test $$? -eq 1 && grep -q 'built without Assimp' build-noassimp/model.err && \
	  build-noassimp/whitted --help | grep -q 'built without Assimp' && \
	  echo "test-no-assimp: model files refused with a clear message"
