# Calls between core objects go down the layers only (util -> planar ->
# kinds -> leaf blocks -> acceleration -> shading -> API -> loaders, the
# loaders through the public rt_* API): tools/check_layers.sh reads the
# edges from nm and fails on any the table there does not allow.
.PHONY: check-layers
check-layers: $(CORE_OBJ)
	@echo "== core objects: calls go down the layers (tools/check_layers.sh)"
	@sh tools/check_layers.sh $(CORE_OBJ)

test: check-layers
