"""Build of the C extension snake._csnake (cffi, API mode) from the repository's C
sources: see snake/_build.py.  Everything else is in pyproject.toml.  Intermediate
files go to the repository's build/python/ (removed by make clean)."""
from setuptools import setup

setup(cffi_modules=["snake/_build.py:ffibuilder"],
      options={"build": {"build_base": "../build/python"}})
