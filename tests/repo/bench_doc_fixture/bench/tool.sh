#!/usr/bin/env bash
# A stand-in benchmark script: --kept N is its only option.
case "${1:-}" in
  -h|--help) echo "Usage: bench/tool.sh [--kept N]"; exit 0 ;;
  --kept) exit 0 ;;
  *) echo "tool: unknown option '$1'" >&2; exit 1 ;;
esac
