"""The errors of a run, apart from the case-file ones (riada.case.CaseError): a module
of its own so that the run loop, the sweeps and the Simulation share them without
importing each other."""


class SimulationError(RuntimeError):
    """The run went unstable (non-finite state, time-step collapse). The engine kept
    the last good state; ``diagnostics`` describes it."""
