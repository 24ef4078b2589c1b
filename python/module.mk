# python/: the Python package (cffi over the kernel's and the controller's C sources),
# its pytest suite and its environment benchmark; both install it into build/venv-python
# with pip (python/venv.sh; PyPI packages, so the first run needs the network).
SCRIPT_TESTS += python/tests/run_pytest.sh
BENCHES += python/bench/bench_envs.sh
