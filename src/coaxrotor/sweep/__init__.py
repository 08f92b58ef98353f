"""Design-space sweeps at scale: a base case plus axes, evaluated in chunks (in-process or on Dask),
streamed to a zarr store opened as an xarray Dataset (``coaxrotor sweep SWEEP.toml``).

``load_sweep(path)`` reads a sweep file (:mod:`coaxrotor.sweep.spec`), ``run_sweep(spec, out)`` runs
it (:mod:`coaxrotor.sweep.runner`), ``open_sweep(store)`` opens the results, ``evaluate_chunk`` is
the one unit of work (:mod:`coaxrotor.sweep.engine`). The batched compiled kernel underneath is
:func:`coaxrotor.sweeps.batch_coaxial`."""

from .engine import OUTPUTS, evaluate_chunk
from .runner import STORE_NAME, SweepSummary, open_sweep, run_sweep
from .spec import EVALUATIONS, SAMPLINGS, SweepError, SweepSpec, load_sweep

__all__ = ["EVALUATIONS", "OUTPUTS", "SAMPLINGS", "STORE_NAME", "SweepError", "SweepSpec", "SweepSummary",
           "evaluate_chunk", "load_sweep", "open_sweep", "run_sweep"]
