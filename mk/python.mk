# Python wheel (python/README.md, "Install").
#   make wheel       $(B)/dist/whitted-<version>-py3-none-manylinux_<glibc>_<arch>.whl:
#                    `pip wheel ./python` in a fresh venv, then auditwheel repair
#                    (grafts libpng into whitted.libs/ and retags it manylinux).
#   make test-wheel  installs that wheel in a second fresh venv and runs the
#                    Python tests from outside the source tree against the
#                    installed copy, type-checks python/tests/typing_use.py
#                    against it with mypy (so py.typed and the hints are
#                    shipped); `pip install ./python` in a third venv runs
#                    the README example too; then, for each other CPython 3.9+ found
#                    (WHEEL_PYTHONS), installs it and runs the README example.
# auditwheel and patchelf (>= 0.14.5, newer than Debian 12's) come from PyPI
# into the build venv.
PYTHON ?= python3
WHEEL_ENV := $(B)/py-wheel-env
WHEEL_TEST_ENV := $(B)/py-wheel-test
WHEEL_DIR := $(B)/dist
# Other interpreters to try the wheel on (pyenv's or Debian's, where present).
WHEEL_PYTHONS ?= $(foreach v,3.9 3.10 3.12 3.13,$(firstword $(wildcard \
                   $(HOME)/.pyenv/versions/$(v).*/bin/python$(v) /usr/bin/python$(v))))

.PHONY: wheel test-wheel
wheel: all
	rm -rf $(WHEEL_ENV) $(B)/py-wheel-raw $(WHEEL_DIR)
	$(PYTHON) -m venv $(WHEEL_ENV)
	$(WHEEL_ENV)/bin/python -m pip install -q --upgrade pip auditwheel patchelf
	WHITTED_LIB=$(CURDIR)/$(B)/libwhitted.so $(WHEEL_ENV)/bin/python -m pip wheel -q --no-deps \
	  -w $(B)/py-wheel-raw ./python
	PATH=$(CURDIR)/$(WHEEL_ENV)/bin:$$PATH $(WHEEL_ENV)/bin/auditwheel repair -w $(WHEEL_DIR) \
	  $(B)/py-wheel-raw/whitted-*.whl
	@ls $(WHEEL_DIR)/whitted-*-py3-none-manylinux_*.whl

test-wheel: wheel
	rm -rf $(WHEEL_TEST_ENV)
	$(PYTHON) -m venv $(WHEEL_TEST_ENV)
	$(WHEEL_TEST_ENV)/bin/python -m pip install -q $(WHEEL_DIR)/whitted-*.whl pytest mypy trimesh tqdm
	cd $(WHEEL_TEST_ENV) && env -u WHITTED_LIB -u PYTHONPATH WHITTED_TEST_INSTALLED=1 \
	  WHITTED_TEST_BUILD=$(CURDIR)/$(B) WHITTED_SCENES=$(CURDIR)/scenes \
	  bin/python -m pytest -q -p no:cacheprovider $(CURDIR)/python/tests
	cd $(WHEEL_TEST_ENV) && env -u PYTHONPATH -u MYPYPATH bin/python -m mypy --no-incremental \
	  $(CURDIR)/python/tests/typing_use.py
	@echo "== pip install ./python, the README's way"; rm -rf $(WHEEL_TEST_ENV)-src; \
	  $(PYTHON) -m venv $(WHEEL_TEST_ENV)-src && \
	  WHITTED_LIB=$(CURDIR)/$(B)/libwhitted.so $(WHEEL_TEST_ENV)-src/bin/python -m pip install -q ./python && \
	  mkdir -p $(WHEEL_TEST_ENV)-src/run/docs && \
	  (cd $(WHEEL_TEST_ENV)-src/run && env -u WHITTED_LIB -u PYTHONPATH ../bin/python \
	    $(CURDIR)/python/examples/readme_example.py) | tee $(WHEEL_TEST_ENV)-src/out.txt && \
	  grep -qx '(320, 480, 3) float32 614400 eye rays' $(WHEEL_TEST_ENV)-src/out.txt
	@set -e; for py in $(WHEEL_PYTHONS); do \
	  echo "== wheel on $$($$py --version)"; rm -rf $(WHEEL_TEST_ENV)-other; \
	  $$py -m venv $(WHEEL_TEST_ENV)-other; \
	  $(WHEEL_TEST_ENV)-other/bin/python -m pip install -q $(WHEEL_DIR)/whitted-*.whl; \
	  mkdir -p $(WHEEL_TEST_ENV)-other/run/docs; \
	  (cd $(WHEEL_TEST_ENV)-other/run && env -u WHITTED_LIB -u PYTHONPATH ../bin/python \
	    $(CURDIR)/python/examples/readme_example.py) | tee $(WHEEL_TEST_ENV)-other/out.txt; \
	  grep -qx '(320, 480, 3) float32 614400 eye rays' $(WHEEL_TEST_ENV)-other/out.txt; \
	done
