"""Files: a test's results (summary.json, results.h5, CSV, VTK, report), specimen and test files
(HDF5, with the engine state), VTK snapshots for ParaView."""

from gbmpp.io.load import LoadedResult, load
from gbmpp.io.results import TestResult
from gbmpp.io.specimen_file import load_specimen, read_test_file, save_specimen, write_test_file

__all__ = [
    "LoadedResult",
    "TestResult",
    "load",
    "load_specimen",
    "read_test_file",
    "save_specimen",
    "write_test_file",
]
