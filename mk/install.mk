# install.mk -- `make test-install` (part of `make test`): tests/install.sh
# installs into a temporary DESTDIR, builds tests/install_app.c against the
# installed .pc files (shared and static), checks PREFIX, LIBDIR,
# uninstall, that CC/CPPFLAGS/CFLAGS/LDFLAGS reach every compile and link
# line, and that neither make nor make install runs a package manager.
.PHONY: test-install
test: test-install
# Not under `make -n`: the line names $(MAKE), so make would run it.
test-install: all
	$(if $(findstring n,$(firstword -$(MAKEFLAGS))),@echo "test-install: not run under make -n",sh tests/install.sh "$(MAKE)" $(B))
