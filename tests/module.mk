# tests/: the cmocka tests are registered by the modules they test; sub-folders with scripts of
# their own describe themselves here.
include tests/vm/vm.mk
SCRIPT_TESTS += tests/install/test_install.sh
include tests/mutate/mutate.mk
SCRIPT_TESTS += tests/docs/test_figures.py
