"""Build of the C extension snake._csnake (cffi, API mode) from the repository's C
sources: see snake/_build.py.  Everything else is in pyproject.toml."""
from setuptools import setup

setup(cffi_modules=["snake/_build.py:ffibuilder"])
