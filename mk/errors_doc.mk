# errors_doc.mk -- docs/errors.md lists every message a user can see: the
# format strings of the NFF parser, rt_render_check, the CLI and the tools
# library's output and scene-file messages (tools/check_errors_doc.py says
# which calls it reads).  Part of make test.
test: check-errors-doc
check-errors-doc:
	@echo "== docs/errors.md lists every user-visible message (tools/check_errors_doc.py)"
	@python3 tools/check_errors_doc.py $(CURDIR)
.PHONY: check-errors-doc
