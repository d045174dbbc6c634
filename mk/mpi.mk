# whitted-mpi: the CLI across the ranks of an MPI job (tools/whitted_mpi.c,
# tools/mpi_render.c).  Built when mpicc is found (Debian: libopenmpi-dev
# openmpi-bin), skipped with a note otherwise.
#   make test-mpi   images and ray counts of 1, 2 and 3 ranks against `whitted`
# Compiled and linked by $(CC) with the flags mpicc would add, so that a
# CC with sanitizers, or clang, builds these objects like all the others.
MPICC ?= mpicc
HAVE_MPI := $(shell command -v $(MPICC) >/dev/null 2>&1 && echo 1)
MPI_CFLAGS = $(shell $(MPICC) --showme:compile 2>/dev/null)
MPI_LIBS = $(shell $(MPICC) --showme:link 2>/dev/null)
MPI_CLI := $(B)/whitted-mpi
.PHONY: test-mpi
ifeq ($(HAVE_MPI),1)
all: $(MPI_CLI)
$(B)/tools/whitted_cli.o: tools/whitted.c include/whitted.h $(wildcard tools/*.h) | $(B)/tools $(NEED_PNG)
	$(CC) $(ALL_CFLAGS) $(PNG_CFLAGS) -Itools -DWHITTED_CLI_NO_MAIN -c $< -o $@
$(B)/tools/mpi_%.o: tools/mpi_%.c include/whitted.h $(wildcard tools/*.h) | $(B)/tools
	$(CC) $(ALL_CFLAGS) $(MPI_CFLAGS) -Itools -c $< -o $@
$(B)/tools/whitted_mpi.o: tools/whitted_mpi.c include/whitted.h $(wildcard tools/*.h) | $(B)/tools
	$(CC) $(ALL_CFLAGS) $(MPI_CFLAGS) -Itools -c $< -o $@
$(MPI_CLI): $(B)/tools/whitted_mpi.o $(B)/tools/mpi_render.o $(B)/tools/whitted_cli.o $(TOOLS_LIB_OBJ) $(STATIC)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(PNG_LIBS) $(ASSIMP_LIBS) $(MPI_LIBS) -lpthread -lm $(LDLIBS)
test-mpi: all
	sh tests/mpi_render.sh $(CURDIR)/$(CLI) $(CURDIR)/$(MPI_CLI) $(SCENES_DIR)
else
test-mpi:
	@echo "== whitted-mpi skipped: no $(MPICC) (Debian: apt-get install libopenmpi-dev openmpi-bin)"
endif
test: test-mpi
ifeq ($(HAVE_MPI),1)
install: install-mpi
.PHONY: install-mpi
install-mpi: $(MPI_CLI)
	install -d $(DESTDIR)$(BINDIR)
	install -m 755 $(MPI_CLI) $(DESTDIR)$(BINDIR)/
uninstall: uninstall-mpi
.PHONY: uninstall-mpi
uninstall-mpi:
	rm -f $(DESTDIR)$(BINDIR)/whitted-mpi
endif
