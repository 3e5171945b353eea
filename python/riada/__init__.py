"""riada: weakly-compressible SPH for hydraulic engineering.

    import riada
    sim = riada.setups.lobovsky_dam_break(H=0.3, dp=0.02)
    sim.advance(1.0)
    print(sim.diagnostics)
"""

__version__ = "0.1.0"

from . import backends, geometry, post, setups  # noqa: E402  (post: the README's riada.post.run_impacts)
from .case import CaseError, load_case  # noqa: E402
from .errors import DamagedRunFile, RunInterrupted, RunWriteError  # noqa: E402
from .io import read_run  # noqa: E402
from .params import PhysicsParams  # noqa: E402
from .simulation import Diagnostics, Simulation, SimulationError  # noqa: E402

__all__ = ["CaseError", "DamagedRunFile", "RunInterrupted", "RunWriteError", "load_case", "read_run", "Diagnostics", "PhysicsParams", "Simulation", "SimulationError", "backends", "geometry", "post", "setups", "__version__"]
