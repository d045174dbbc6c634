# The README's C example must compile warning-free against the header and
# run: extract the ```c block, build it against the static library, run it.
test: test-readme
test-readme: $(STATIC)
	@echo "== README C example compiles and runs"
	@sed -n '/^```c$$/,/^```$$/p' README.md | sed '1d;$$d' > $(B)/readme_example.c
	@$(CC) -std=c99 -pedantic -Wall -Wextra -Werror -Iinclude $(B)/readme_example.c $(STATIC) -lm -o $(B)/readme_example
	@$(B)/readme_example
.PHONY: test-readme
