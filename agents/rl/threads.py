"""Thread counts while a policy trains or plays: :func:`one_thread`.

Importing this module imports neither torch nor numba (they are imported when the block runs).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["one_thread"]


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """torch and the batched env's numba kernel on one thread each for the block (restored
    after).

    numba's OpenMP threading layer shares torch's OpenMP runtime: its parallel loops reset the
    thread count torch's layers then run on, and two sets of spinning threads on two cores made
    training 6-7x slower than one thread each (measured: 1,100 against 7,700 env steps/s,
    ppo-suite.yml, this 2-core machine); two trainings run side by side instead (``mount-env
    train --seeds ... --workers 2``). One torch thread also makes a seed train (and a policy
    play) to the same numbers in a local process as in a Ray task: torch's sums change with its
    thread count.
    """
    import numba
    import torch

    before = numba.get_num_threads(), torch.get_num_threads()
    numba.set_num_threads(1)
    torch.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(before[0])
        torch.set_num_threads(before[1])
