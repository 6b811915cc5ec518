"""Peer solvers the benchmarks measure against, loaded at their best (docs/benchmarks.md)."""
import ctypes
import glob
import os


def load_opensees():
    """``openseespy.opensees`` if the ``bench`` extra is installed, else None."""
    import importlib.util

    spec = importlib.util.find_spec("openseespylinux")
    if spec is None:
        return None
    libdir = os.path.join(os.path.dirname(spec.origin), "lib")
    # the wheel's module has no RPATH to its bundled BLAS/LAPACK: preload them
    for name in ("libquadmath.so.0", "libgfortran.so.4", "libgomp.so.1", "libblas.so.3", "liblapack.so.3"):
        for path in glob.glob(os.path.join(libdir, name)):
            ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    import openseespy.opensees as ops

    return ops
