"""The errors of a run, apart from the case-file ones (riada.case.CaseError): a module
of its own so that the run loop, the sweeps and the Simulation share them without
importing each other."""


class SimulationError(RuntimeError):
    """The run went unstable (non-finite state, time-step collapse). The engine kept
    the last good state; ``diagnostics`` describes it."""


class RunInterrupted(RuntimeError):
    """Ctrl-C (or SIGTERM) arrived before the run had written anything, e.g. while it
    settled: nothing is left to resume, and the same command starts over."""
