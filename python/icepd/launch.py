"""Running icepd from Python: the executable, the MPI launcher this machine needs, the load average."""
import os, subprocess

from . import ROOT


def icepd_exe(build=None):
    """The icepd executable: $ICEPD, else BUILD/bin/icepd (BUILD default: the repository's build/)."""
    if build is None and os.environ.get("ICEPD"):
        return os.environ["ICEPD"]
    return os.path.join(build or os.path.join(ROOT, "build"), "bin", "icepd")


def mpiexec(n):
    """The launcher for n ranks; as root, OpenMPI wants to be told (--allow-run-as-root)."""
    return ["mpiexec", "--oversubscribe", "-n", str(n)] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])


def launcher(n):
    """Like mpiexec(n), but nothing for one rank (the executable runs as a singleton)."""
    return [] if n == 1 else mpiexec(n)


def loadavg():
    """The machine's 1-minute load average, as printed beside every measured time."""
    return open("/proc/loadavg").read().split()[0]


def build(build_dir, targets=("icepd",)):
    """Configure (Release) and build the named targets in build_dir; returns build_dir/bin."""
    subprocess.run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build_dir, "-j2", "--target"] + list(targets), check=True, stdout=subprocess.DEVNULL)
    return os.path.join(build_dir, "bin")


def split_extra(argv):
    """A script's own arguments, and the icepd options after a lone --."""
    if "--" in argv:
        return argv[:argv.index("--")], argv[argv.index("--") + 1:]
    return argv, []
