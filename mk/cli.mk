# cli.mk -- the CLI as people and scripts use it (tests/cli_usage.sh):
# exit codes, messages, progress, Ctrl-C, output checks.  Part of make test.
test: test-cli-usage
test-cli-usage: all
	sh tests/cli_usage.sh $(CURDIR)/$(CLI) $(SCENES_DIR)
.PHONY: test-cli-usage
