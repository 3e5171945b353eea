"""Files of a run: VTK particle snapshots (ParaView), the time-series CSV, HDF5
checkpoints, the run folder (resolved case, run.json). Open formats, each read back
in the tests by a real reader (VTK, pandas, h5py)."""

from .checkpoint import read_checkpoint, write_checkpoint
from .results import RunResult, read_run
from .rundir import RunDir, RunDirBusy
from .timeseries import TimeSeriesWriter
from .vtk import PvdSeries, read_particles, write_particles

__all__ = ["PvdSeries", "RunDir", "RunDirBusy", "RunResult", "read_run", "TimeSeriesWriter", "read_checkpoint", "read_particles", "write_checkpoint",
           "write_particles"]
