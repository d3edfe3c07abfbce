"""Reading a results file while `h2vtol run` is still writing it (the tests that interrupt runs)."""
import h5py


def progress_of(partial):
    """/progress/completed_rows of a file being written (read without HDF5's file lock: the
    writer only ever changes raw data, so its metadata on disk stays whole), or -1."""
    try:
        with h5py.File(partial, "r", locking=False) as f:
            return int(f["progress/completed_rows"][()])
    except Exception:
        return -1
