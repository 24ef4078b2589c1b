# Mutation testing (not part of make test; tests/mutate/mutate.py, docs/testing.md):
#   make mutate         the issue table's known mutations, then sampled regexp mutants per
#                       module (MUTATE_MAX=40 per module, MUTATE_SEED=1, MUTATE_JOBS=2,
#                       MUTATE_MODULES="kernel firmware_ctrl wire nav metrics")
#   make mutate-known   the known mutations only: each must fail a test named for its feature
.PHONY: mutate mutate-known
mutate-known: all $(TESTS)
	@tests/mutate/known_mutants.sh
mutate: all $(TESTS)
	@tests/mutate/known_mutants.sh
	@tests/mutate/mutate.py sample
