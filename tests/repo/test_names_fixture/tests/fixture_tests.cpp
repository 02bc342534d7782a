// Fixture of tests/repo/doc_test_names.py (not compiled): the tests its docs may name.
TEST(Kept, Passes) {}
TEST_P(Swept, AtEveryLevel) {}
INSTANTIATE_TEST_SUITE_P(Levels, Swept, Values(1));
