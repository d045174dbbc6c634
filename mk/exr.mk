# exr.mk -- OpenEXR output (tools/image_exr.c) through OpenEXRCore, the C
# API of Debian's libopenexr-dev.  Optional: when pkg-config does not find
# OpenEXR the build says so once and .exr output reports that it is
# missing; everything else is unchanged.  Only libOpenEXRCore is linked
# (not the C++ libraries pkg-config lists).
EXR_FOUND := $(shell $(PKG_CONFIG) --exists OpenEXR 2>/dev/null && echo 1)
ifeq ($(EXR_FOUND),1)
# -isystem: OpenEXR's headers use C11 anonymous unions, which -pedantic
# -std=c99 would warn about in every build.
EXR_CFLAGS := $(patsubst -I%,-isystem %,$(filter -I%,$(shell $(PKG_CONFIG) --cflags OpenEXR)))
EXR_LIBS := $(filter -L%,$(shell $(PKG_CONFIG) --libs OpenEXR)) \
  $(filter -lOpenEXRCore%,$(shell $(PKG_CONFIG) --libs OpenEXR))
$(B)/tools/image_exr.o: ALL_CFLAGS += $(EXR_CFLAGS) -DWHITTED_HAVE_EXR
PNG_LIBS += $(EXR_LIBS)
else
ifeq ($(filter clean,$(MAKECMDGOALS)),)
$(info whitted: OpenEXR not found (install libopenexr-dev for .exr output); building without it)
endif
endif

# The build without OpenEXR still builds and says why .exr fails (CI).
test-no-exr:
	$(MAKE) --no-print-directory B=build-noexr EXR_FOUND=0 all build-noexr/tests/static_image_formats
	build-noexr/tests/static_image_formats
	@build-noexr/whitted render -q -W 8 -H 8 -o build-noexr/x.exr 2> build-noexr/exr.err; \
	  test $$? -eq 1 && grep -q 'no OpenEXR support' build-noexr/exr.err && echo "test-no-exr: .exr refused with a clear message"
.PHONY: test-no-exr
