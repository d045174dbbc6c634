# The README's C example must compile warning-free against the header and
# run: extract the first ```c block, build it against the static library, run it.
test: test-readme
test-readme: $(STATIC)
	@echo "== README C example compiles and runs"
	@awk '/^```c$$/ {grab = 1; next} grab && /^```$$/ {exit} grab' README.md > $(B)/readme_example.c
	@$(CC) -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude $(B)/readme_example.c $(STATIC) -lm -o $(B)/readme_example
	@$(B)/readme_example
.PHONY: test-readme
