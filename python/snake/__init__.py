"""snake: Python bindings of the planar snake robot's C libraries.

* :class:`Model`, :class:`Data`: the dynamics kernel (forward and inverse dynamics, mass
  matrix, Jacobians, stepping, centre of mass, link poses), numpy views of the state.
* :class:`Config`, :class:`Controller`: the robot's controller library.
* :func:`run_scenario`: a scenario through the repository's snake-run program, summary
  as a dict and log as numpy arrays or a pandas DataFrame.
* :mod:`snake.envs` (needs gymnasium): ``snake/Tracking-v0``, single and vectorised.

The C code is the repository's kernel/ and firmware_ctrl/ sources, compiled by cffi
when the package is installed (``pip install ./python``).  Docs: docs/python.md.
"""
from .controller import Config, Controller
from .kernel import Data, KernelWarning, Model, default_dt
from .runner import Run, find_program, log_path, read_log, run_scenario

__all__ = ["Model", "Data", "KernelWarning", "default_dt", "Config", "Controller",
           "run_scenario", "read_log", "log_path", "find_program", "Run"]
__version__ = "0.1.0"
