"""What the fault tests ask of an HDF5 file left behind (kill_run, kill_sweep, output_faults)."""
import h5py


def readable(path):
    """The file opens and every dataset in it reads."""
    try:
        with h5py.File(path, "r") as f:
            f.visititems(lambda name, obj: obj[()] if isinstance(obj, h5py.Dataset) else None)
        return True
    except Exception:
        return False


def complete_result(path):
    """A readable run result with its status."""
    if not readable(path):
        return False
    with h5py.File(path, "r") as f:
        return "status" in f.attrs
