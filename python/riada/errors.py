"""The errors of a run, apart from the case-file ones (riada.case.CaseError): a module
of its own so that the run loop, the sweeps and the Simulation share them without
importing each other."""


class SimulationError(RuntimeError):
    """The run went unstable (non-finite state, time-step collapse). The engine kept
    the last good state; ``diagnostics`` describes it."""


class RunInterrupted(RuntimeError):
    """Ctrl-C (or SIGTERM) arrived before the run had written anything, e.g. while it
    settled: nothing is left to resume, and the same command starts over."""


class RunWriteError(RuntimeError):
    """The run folder cannot be written: the disk is full, the folder is read-only or
    not ours, a parent is missing, a file-size limit was reached. Everything written
    before stays as it was (every file is replaced whole, riada.io.atomic); a run that
    had started keeps its last complete checkpoint and snapshot. Exit code 3."""


class DamagedRunFile(RuntimeError):
    """A file of a run folder cannot be read back (truncated, not what riada wrote):
    run.json, a checkpoint, the snapshot list, the time series. The message names the
    file and what still can be used. Exit code 2, like a bad case: nothing is written."""


_WHY = {  # errno name -> what a user should read
    "ENOSPC": "the disk is full",
    "EDQUOT": "the disk quota is used up",
    "EFBIG": "a file-size limit was reached (ulimit -f)",
    "EROFS": "the file system is read-only",
    "EACCES": "permission denied",
    "EPERM": "permission denied",
    "ENOENT": "a folder on the way does not exist",
    "ENOTDIR": "a part of the path is a file, not a folder",
    "EISDIR": "a folder stands where a file goes",
    "EIO": "the device reported an input/output error",
}


def why(e: OSError) -> str:
    """One phrase for an OSError: what went wrong, in words, with the system's text."""
    import errno

    name = errno.errorcode.get(e.errno or 0, "")
    text = e.strerror or str(e)
    return f"{_WHY[name]} ({text})" if name in _WHY else text


def write_error(e: OSError, what: str) -> RunWriteError:
    """A RunWriteError for an OSError met while writing `what` (a file or folder)."""
    return RunWriteError(f"cannot write {what}: {why(e)}")
