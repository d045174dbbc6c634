# models.mk -- model files (issue 17, docs/formats.md).
#   make model-image   docs/images/model.png: the showcase OBJ that
#                      tools/models/showcase.py writes, rendered with the
#                      framing camera and the default rig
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
