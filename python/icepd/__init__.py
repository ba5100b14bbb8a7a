"""IcePD's Python side, shared by postprocess/, bench/ and tests/cli/.

    results   a run's files: summary.json, the CSV histories (load, energy, reactions, cracks)
    series    operations on a history: running means, peaks, the load's fall, values at a time
    launch    the icepd executable, mpiexec with this machine's flags, the load average
    stats     distribution-free judges of two ensembles (Mann-Whitney, bootstrap of the medians)
    ensemble  an ensemble's members and their metrics
    damage    the damage field's top views and the cracks on rings (seed Eq. 8's index)
    fpb       the four-point-bending beam's primary quantities and the experiment's figures

The package is on Python's path after ./quickstart (a .pth file in the user's site folder); in any
other set-up, export PYTHONPATH=<the repository>/python.  Nothing here does physics: it reads what
icepd wrote.
"""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
"""The repository's top folder (the one holding CMakeLists.txt)."""
