bench:
	bench/tool.sh --kept 4
