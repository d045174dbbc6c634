# abi_list.mk -- every public struct of include/whitted.h is folded into
# RT_ABI_CHECK (tools/check_abi_list.py reads the header).  Part of make test.
test: check-abi-list
check-abi-list:
	@echo "== every public struct is in RT_PUBLIC_STRUCTS (tools/check_abi_list.py)"
	@python3 tools/check_abi_list.py include/whitted.h
.PHONY: check-abi-list
