"""Free-vortex wake method (FVM) for single and coaxial rotors (paper, "FVM Analysis of a Coaxial").

Public entry points: :func:`solve_fvm` (fixed collectives), :func:`trim_fvm` (thrust target, torque
balance for a coaxial), :class:`FVMSettings`, the result types and the Biot-Savart backend
interface. Physics modules here never print, read files or plot; ``export`` writes VTK files (an
I/O module on top of the physics); the paper's figures are written by :mod:`coaxrotor.reproduce.fvm`.
"""

from .backend import BiotSavartBackend, CPUBackend, get_backend
from .integrators import DEFAULT_PC2B_CONSTANT, ExplicitEuler, PredictorCorrector, make_integrator
from .results import FVMRotorResult, FVMSolution, WakeGeometry
from .settings import FVMSettings
from .solver import RotorWakeProblem, solve_fvm, trim_fvm, trim_sweep_fvm

__all__ = [
    "BiotSavartBackend",
    "CPUBackend",
    "DEFAULT_PC2B_CONSTANT",
    "ExplicitEuler",
    "FVMRotorResult",
    "FVMSettings",
    "FVMSolution",
    "PredictorCorrector",
    "RotorWakeProblem",
    "convergence_study",
    "WakeGeometry",
    "get_backend",
    "make_integrator",
    "solve_fvm",
    "trim_fvm",
    "trim_sweep_fvm",
]


def __getattr__(name):
    # lazy, so that ``python -m coaxrotor.fvm.convergence`` does not import the module twice
    if name == "convergence_study":
        from .convergence import convergence_study

        return convergence_study
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
