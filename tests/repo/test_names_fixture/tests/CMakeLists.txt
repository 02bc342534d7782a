# Fixture of tests/repo/doc_test_names.py (never added to the build).
add_test(NAME kept_check COMMAND true)
add_test(NAME swept_${level} COMMAND true)
