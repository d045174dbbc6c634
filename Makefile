# whitted -- GNU make build.  `make` builds the static and shared library
# and the CLI; `make test` runs every test; `make demo` renders demo.png.
VERSION_MAJOR := 0
VERSION := 0.1.0
PREFIX ?= /usr/local
DESTDIR ?=

CC ?= cc
WARN := -std=c99 -pedantic -Wall -Wextra -Wshadow -Wmissing-prototypes
OPT ?= -O2
CFLAGS ?= $(OPT)
ALL_CFLAGS := $(WARN) $(CFLAGS) -Iinclude -fPIC -D_POSIX_C_SOURCE=200809L
PKG_CONFIG ?= pkg-config
PNG_CFLAGS = $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS = $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null)
CHECK_CFLAGS = $(shell $(PKG_CONFIG) --cflags check 2>/dev/null)
CHECK_LIBS = $(shell $(PKG_CONFIG) --libs check 2>/dev/null)

B := build
# The SPD scenes the tests, reports and benchmarks read (vendored, scenes/README.md).
SCENES_DIR := $(CURDIR)/scenes
CORE_SRC := $(wildcard src/*.c)
CORE_OBJ := $(patsubst src/%.c,$(B)/core/%.o,$(CORE_SRC))
# The traversal is built a second time for AVX2 where the compiler targets
# x86 and accepts -mavx2; src/bvh_dispatch.c picks it at run time.
AVX2_TU := $(shell $(CC) -dumpmachine 2>/dev/null | grep -qE '^(x86_64|i.86)' && \
             echo 'int x;' | $(CC) -mavx2 -x c -c - -o /dev/null 2>/dev/null && echo 1)
ifeq ($(AVX2_TU),1)
CORE_OBJ += $(B)/core/bvh_traverse_avx2.o
ALL_CFLAGS += -DWHITTED_AVX2_TU
endif
TOOLS_LIB_SRC := tools/image_io.c tools/parallel.c tools/scene_file.c tools/camera_path.c
# Scene-file readers beyond NFF (issue 17): the camera of files without one.
TOOLS_LIB_SRC += tools/camera_frame.c
TOOLS_LIB_OBJ := $(patsubst tools/%.c,$(B)/tools/%.o,$(TOOLS_LIB_SRC))
CLI_OBJ := $(B)/tools/whitted.o
TEST_SRC := $(wildcard tests/check_*.c)
TEST_OBJ := $(patsubst tests/%.c,$(B)/tests/%.o,$(TEST_SRC))

STATIC := $(B)/libwhitted.a
SHARED := $(B)/libwhitted.so.$(VERSION)
SONAME := libwhitted.so.$(VERSION_MAJOR)
TOOLS_SHARED := $(B)/libwhitted_tools.so
CLI := $(B)/whitted

.PHONY: all deps test test-python demo bench clean install uninstall
all: deps $(STATIC) $(SHARED) $(TOOLS_SHARED) $(CLI) $(B)/whitted.pc

# Installs the build dependencies on a fresh Debian machine, only when
# pkg-config cannot find them (so it is a no-op, and needs no root, after).
# Debian packages, as root or through sudo (a shell fragment; the package
# names follow it).
APT_INSTALL = SUDO=; [ "$$(id -u)" = 0 ] || SUDO=sudo; $$SUDO apt-get update -qq && $$SUDO apt-get install -y -qq
deps:
	@if ! $(PKG_CONFIG) --exists libpng check 2>/dev/null; then \
	  echo "whitted: installing build dependencies (libpng-dev check pkg-config)"; \
	  $(APT_INSTALL) libpng-dev check pkg-config >/dev/null; \
	fi

$(B)/core/%.o: src/%.c include/whitted.h $(wildcard src/*.h) | $(B)/core
	$(CC) $(ALL_CFLAGS) -c $< -o $@
$(B)/core/bvh_traverse_avx2.o: src/bvh_traverse.c include/whitted.h $(wildcard src/*.h) | $(B)/core
	$(CC) $(ALL_CFLAGS) -mavx2 -DBVH_SUFFIX=_avx2 -c $< -o $@
$(B)/tools/%.o: tools/%.c include/whitted.h $(wildcard tools/*.h) | $(B)/tools deps
	$(CC) $(ALL_CFLAGS) $(PNG_CFLAGS) -Itools -c $< -o $@
$(B)/tests/%.o: tests/%.c include/whitted.h $(wildcard tests/*.h) $(wildcard src/*.h) | $(B)/tests deps
	$(CC) $(ALL_CFLAGS) $(CHECK_CFLAGS) -Isrc -Itools -c $< -o $@
$(B)/core $(B)/tools $(B)/tests:
	mkdir -p $@

$(STATIC): $(CORE_OBJ)
	rm -f $@ && ar rcs $@ $^
$(SHARED): $(CORE_OBJ) src/whitted.map
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=src/whitted.map -o $@ $(CORE_OBJ) -lm
	ln -sf libwhitted.so.$(VERSION) $(B)/$(SONAME)
	ln -sf $(SONAME) $(B)/libwhitted.so
$(TOOLS_SHARED): $(TOOLS_LIB_OBJ) $(SHARED)
	$(CC) -shared -o $@ $(TOOLS_LIB_OBJ) -L$(B) -lwhitted $(PNG_LIBS) -lpthread -lm -Wl,-rpath,'$$ORIGIN'
$(CLI): $(CLI_OBJ) $(TOOLS_LIB_OBJ) $(STATIC)
	$(CC) -o $@ $(CLI_OBJ) $(TOOLS_LIB_OBJ) $(STATIC) $(PNG_LIBS) -lpthread -lm
$(B)/whitted.pc: Makefile
	printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: whitted\nDescription: allocation-free Whitted ray tracer\nVersion: %s\nLibs: -L$${libdir} -lwhitted\nLibs.private: -lm\nCflags: -I$${includedir}\n' '$(PREFIX)' '$(VERSION)' > $@

# Unit tests: every tests/check_<module>.c is its own Check program, built
# against the static library; those that use only the public API (they do
# not include internal.h) are built against the shared library as well.
TEST_NAMES := $(patsubst tests/check_%.c,%,$(TEST_SRC))
PUBLIC_TESTS := $(patsubst tests/check_%.c,%,$(shell grep -L 'internal.h' $(TEST_SRC) /dev/null 2>/dev/null | grep tests/))
STATIC_TESTS := $(addprefix $(B)/tests/static_,$(TEST_NAMES))
SHARED_TESTS := $(addprefix $(B)/tests/shared_,$(PUBLIC_TESTS))
TEST_LIBS = $(CHECK_LIBS) $(PNG_LIBS) -lpthread -lm

$(B)/tests/static_%: $(B)/tests/check_%.o $(STATIC) $(TOOLS_LIB_OBJ)
	$(CC) -o $@ $< $(TOOLS_LIB_OBJ) $(STATIC) $(TEST_LIBS)
$(B)/tests/shared_%: $(B)/tests/check_%.o $(SHARED) $(TOOLS_SHARED)
	$(CC) -o $@ $< -L$(B) -lwhitted_tools -lwhitted $(TEST_LIBS) -Wl,-rpath,'$$ORIGIN/..'

test: all $(STATIC_TESTS) $(SHARED_TESTS)
	@echo "== core objects: no allocator symbols"
	@! nm -u $(CORE_OBJ) | grep -wE 'malloc|calloc|realloc|free|aligned_alloc|posix_memalign'
	@echo "== exported symbols are exactly the public rt_* API"
	@! nm -D --defined-only $(SHARED) | awk '$$2 ~ /[TDBR]/ {print $$3}' | grep -v '^rt_'
	@set -e; for t in $(STATIC_TESTS) $(SHARED_TESTS); do \
	  echo "== $$t"; WHITTED_SCENES=$(SCENES_DIR) $$t; done
	@if [ -d python/tests ]; then echo "== python tests"; $(MAKE) --no-print-directory test-python; fi

-include $(wildcard mk/*.mk)

# The CLI writes images atomically and stops cleanly on SIGINT (mk/hardening.mk).
test: test-cli

# The Python tests need pytest and numpy (the binding itself does not need
# numpy); on a fresh machine they are installed here, as deps does for C:
# Debian's packages for Debian's python3 (its pip refuses, PEP 668), pip
# for any other python3 (pyenv, a venv).
test-python: all
	@python3 -c 'import pytest, numpy' 2>/dev/null || { \
	  echo "whitted: installing Python test dependencies (pytest numpy)"; \
	  if [ "$$(command -v python3)" = /usr/bin/python3 ] && command -v apt-get >/dev/null; then \
	    $(APT_INSTALL) python3-pytest python3-numpy >/dev/null; \
	  else python3 -m pip install -q pytest numpy; fi; }
	WHITTED_LIB=$(CURDIR)/$(B)/libwhitted.so python3 -m pytest -q python/tests

demo: all
	$(CLI) render -o demo.png
	@echo "wrote demo.png"

install: all
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/bin
	install -m 644 include/whitted.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(STATIC) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(SHARED) $(DESTDIR)$(PREFIX)/lib/
	ln -sf libwhitted.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(PREFIX)/lib/libwhitted.so
	install -m 644 $(B)/whitted.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/
	install -m 755 $(CLI) $(DESTDIR)$(PREFIX)/bin/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/include/whitted.h $(DESTDIR)$(PREFIX)/lib/libwhitted.a \
	  $(DESTDIR)$(PREFIX)/lib/libwhitted.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/$(SONAME) \
	  $(DESTDIR)$(PREFIX)/lib/libwhitted.so $(DESTDIR)$(PREFIX)/lib/pkgconfig/whitted.pc \
	  $(DESTDIR)$(PREFIX)/bin/whitted

clean:
	rm -rf $(B) demo.png
.SECONDARY:
