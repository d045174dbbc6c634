# Python wheels (python/README.md, "Install").
#   make wheel       two wheels in $(B)/dist, both `pip wheel ./python` in a
#                    fresh venv, then `auditwheel repair`:
#                    - whitted-<v>-py3-none-manylinux_2_34_<arch>.whl, the full
#                      build (libpng, libjpeg, Assimp, OpenEXR grafted into
#                      whitted.libs/): Debian 12's libraries need glibc 2.34
#                      (pthread in libc, GLIBCXX_3.4.29 of Assimp);
#                    - whitted-<v>-py3-none-manylinux2014_<arch>.whl (= 2_17),
#                      the portable build: the core and the tools library
#                      compiled by `zig cc` against glibc 2.17 (ziglang from
#                      PyPI), without libpng/libjpeg/Assimp/OpenEXR (PNG is
#                      encoded by python/whitted/image.py with zlib).  libgcc.a
#                      gives __cpu_model (the AVX2 dispatch): else zig's
#                      compiler_rt comes with it and replaces glibc's sinf,
#                      cosf, expf, ... (musl's: other last bits).
#                    pip takes the 2_34 wheel where glibc >= 2.34, else 2014.
#                    python/wheel_check.py checks each wheel's libraries
#                    against its tag (objdump -T: no GLIBC_ symbol newer).
#   make test-wheel  installs each wheel in a fresh venv and runs the
#                    Python tests from outside the source tree against the
#                    installed copy (the Jupyter kernel test too:
#                    jupyter_client + ipykernel in the venv), type-checks
#                    python/tests/typing_use.py against the full one with
#                    mypy (so py.typed and the hints are shipped);
#                    `pip install ./python` in a third venv runs the README
#                    example too; then, for each other CPython 3.9+ found
#                    (WHEEL_PYTHONS), installs each wheel and runs the README
#                    example.
# auditwheel, patchelf (>= 0.14.5, newer than Debian 12's) and ziglang come
# from PyPI into the build venv.
PYTHON ?= python3
WHEEL_ENV := $(B)/py-wheel-env
WHEEL_TEST_ENV := $(B)/py-wheel-test
WHEEL_DIR := $(B)/dist
# Other interpreters to try the wheel on (pyenv's or Debian's, where present).
WHEEL_PYTHONS ?= $(foreach v,3.9 3.10 3.12 3.13,$(firstword $(wildcard \
                   $(HOME)/.pyenv/versions/$(v).*/bin/python$(v) /usr/bin/python$(v))))

WHEEL_ARCH := $(shell uname -m)
WHEEL_PORTABLE_B := $(B)/portable
ZIG_CC = $(CURDIR)/$(WHEEL_ENV)/bin/python -m ziglang cc -target $(WHEEL_ARCH)-linux-gnu.2.17
# The test venvs' packages besides the wheel (pip caches them).
WHEEL_TEST_PKGS := pytest mypy trimesh tqdm jupyter_client ipykernel

.PHONY: wheel test-wheel
wheel: all
	rm -rf $(WHEEL_ENV) $(B)/py-wheel-raw $(B)/py-wheel-raw-portable $(WHEEL_DIR) $(WHEEL_PORTABLE_B)
	$(PYTHON) -m venv $(WHEEL_ENV)
	$(WHEEL_ENV)/bin/python -m pip install -q --upgrade pip auditwheel patchelf ziglang
	WHITTED_LIB=$(CURDIR)/$(B)/libwhitted.so $(WHEEL_ENV)/bin/python -m pip wheel -q --no-deps \
	  -w $(B)/py-wheel-raw ./python
	PATH=$(CURDIR)/$(WHEEL_ENV)/bin:$$PATH $(WHEEL_ENV)/bin/auditwheel repair -w $(WHEEL_DIR) \
	  $(B)/py-wheel-raw/whitted-*.whl
	@echo "== the portable build (zig cc, glibc 2.17, no libpng/libjpeg/Assimp/OpenEXR)"
	$(MAKE) --no-print-directory B=$(WHEEL_PORTABLE_B) CC='$(ZIG_CC)' AVX2_TU=$(AVX2_TU) PNG_FOUND=0 EXR_FOUND=0 \
	  JPEG_FOUND= ASSIMP_CFLAGS= ASSIMP_LIBS= LDLIBS="$$(gcc -print-libgcc-file-name)" \
	  $(WHEEL_PORTABLE_B)/libwhitted.so.$(VERSION) $(WHEEL_PORTABLE_B)/libwhitted_tools.so.$(VERSION)
	@# The Makefile's AVX2 probe (`-c - -o /dev/null`) still runs in the sub-make, and zig
	@# writes its object to ./-.o whatever -o says.
	rm -f -- -.o
	WHITTED_LIB=$(CURDIR)/$(WHEEL_PORTABLE_B)/libwhitted.so $(WHEEL_ENV)/bin/python -m pip wheel -q \
	  --no-deps -w $(B)/py-wheel-raw-portable ./python
	PATH=$(CURDIR)/$(WHEEL_ENV)/bin:$$PATH $(WHEEL_ENV)/bin/auditwheel repair \
	  --plat manylinux2014_$(WHEEL_ARCH) -w $(WHEEL_DIR) $(B)/py-wheel-raw-portable/whitted-*.whl
	$(WHEEL_ENV)/bin/python python/wheel_check.py $(WHEEL_DIR)/whitted-*.whl
	@ls $(WHEEL_DIR)/whitted-*-py3-none-manylinux_2_34_*.whl $(WHEEL_DIR)/whitted-*-py3-none-manylinux2014_*.whl

# One wheel's test: $(1) the wheel's pattern, $(2) the venv.
define wheel_suite
	rm -rf $(2)
	$(PYTHON) -m venv $(2)
	$(2)/bin/python -m pip install -q $(1) $(WHEEL_TEST_PKGS)
	cd $(2) && env -u WHITTED_LIB -u PYTHONPATH WHITTED_TEST_INSTALLED=1 \
	  WHITTED_TEST_BUILD=$(CURDIR)/$(B) WHITTED_SCENES=$(CURDIR)/scenes \
	  bin/python -m pytest -q -p no:cacheprovider $(CURDIR)/python/tests
endef

FULL_WHEEL = $(WHEEL_DIR)/whitted-*-py3-none-manylinux_2_34_*.whl
PORTABLE_WHEEL = $(WHEEL_DIR)/whitted-*-py3-none-manylinux2014_*.whl

test-wheel: wheel
	@echo "== the full wheel"
	$(call wheel_suite,$(FULL_WHEEL),$(WHEEL_TEST_ENV))
	cd $(WHEEL_TEST_ENV) && env -u PYTHONPATH -u MYPYPATH bin/python -m mypy --no-incremental \
	  $(CURDIR)/python/tests/typing_use.py
	@echo "== pip's choice of the two on this machine: the full one (glibc $$(ldd --version | head -1 | grep -o '[0-9.]*$$'))"
	rm -rf $(WHEEL_TEST_ENV)-pick && $(WHEEL_TEST_ENV)/bin/python -m pip download -q --no-index --no-deps \
	  --find-links $(WHEEL_DIR) -d $(WHEEL_TEST_ENV)-pick whitted && ls $(WHEEL_TEST_ENV)-pick | grep -q manylinux_2_34
	@echo "== the portable wheel"
	$(call wheel_suite,$(PORTABLE_WHEEL),$(WHEEL_TEST_ENV)-portable)
	@echo "== pip install ./python, the README's way"; rm -rf $(WHEEL_TEST_ENV)-src; \
	  $(PYTHON) -m venv $(WHEEL_TEST_ENV)-src && \
	  WHITTED_LIB=$(CURDIR)/$(B)/libwhitted.so $(WHEEL_TEST_ENV)-src/bin/python -m pip install -q ./python && \
	  mkdir -p $(WHEEL_TEST_ENV)-src/run/docs && \
	  (cd $(WHEEL_TEST_ENV)-src/run && env -u WHITTED_LIB -u PYTHONPATH ../bin/python \
	    $(CURDIR)/python/examples/readme_example.py) | tee $(WHEEL_TEST_ENV)-src/out.txt && \
	  grep -qx '(320, 480, 3) float32 614400 eye rays' $(WHEEL_TEST_ENV)-src/out.txt
	@set -e; for py in $(WHEEL_PYTHONS); do \
	  rm -rf $(WHEEL_TEST_ENV)-other; $$py -m venv $(WHEEL_TEST_ENV)-other; \
	  $(WHEEL_TEST_ENV)-other/bin/python -m pip install -q numpy; \
	  for whl in $(FULL_WHEEL) $(PORTABLE_WHEEL); do \
	    echo "== $$(basename $$whl) on $$($$py --version)"; \
	    $(WHEEL_TEST_ENV)-other/bin/python -m pip install -q --force-reinstall --no-deps $$whl; \
	    mkdir -p $(WHEEL_TEST_ENV)-other/run/docs; \
	    (cd $(WHEEL_TEST_ENV)-other/run && env -u WHITTED_LIB -u PYTHONPATH ../bin/python \
	      $(CURDIR)/python/examples/readme_example.py) | tee $(WHEEL_TEST_ENV)-other/out.txt; \
	    grep -qx '(320, 480, 3) float32 614400 eye rays' $(WHEEL_TEST_ENV)-other/out.txt; \
	  done; \
	done
