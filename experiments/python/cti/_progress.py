"""Progress of cti.run_experiment: what a callback is given after each case, and the default bar."""
from __future__ import annotations

import contextlib
import sys
from dataclasses import dataclass
from typing import Callable, Iterator, Optional, Union


@dataclass(frozen=True)
class CaseProgress:
    """The run after one more case was recorded.

    done: cases of the experiment recorded (earlier sessions included) of total; ran: cases
    finished in this session of to_run; failed and not_run: among those recorded;
    elapsed_s: of this session. case, formulation, seed, ok, error and wall_s describe the
    case just recorded.
    """

    done: int
    total: int
    ran: int
    to_run: int
    failed: int
    not_run: int
    elapsed_s: float
    case: str
    formulation: str
    seed: int
    ok: bool
    error: str
    wall_s: float


def _tqdm():
    """tqdm's class for this front end (the notebook widget where it can draw one), or None."""
    try:
        import tqdm
    except ImportError:
        return None
    if _in_notebook():
        try:
            import ipywidgets  # noqa: F401  (tqdm's notebook bar needs it)
            from tqdm.notebook import tqdm as bar

            return bar
        except ImportError:
            pass
    return tqdm.tqdm


def _in_notebook() -> bool:
    """Running in a Jupyter kernel."""
    return "ipykernel" in sys.modules


def _interactive() -> bool:
    """A person is watching: a notebook, or standard error on a terminal."""
    if _in_notebook():
        return True
    try:
        return sys.stderr is not None and sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


@contextlib.contextmanager
def _progress_reporter(progress: Union[bool, Callable[[CaseProgress], object], None]) -> Iterator[Optional[Callable]]:
    """The callback _cti._run_experiment calls with a dict per case, for `progress` as
    run_experiment takes it; closes the bar at the end."""
    if progress is False:
        yield None
        return
    if callable(progress) and not isinstance(progress, bool):
        yield lambda d: progress(CaseProgress(**d))
        return
    if progress is None and not _interactive():
        yield None  # a script's or a test's output stays as it was
        return
    bar_class = _tqdm()
    if bar_class is None:
        if progress is True:
            raise ImportError("progress=True draws the bar with tqdm, which is not installed (Debian: python3-tqdm)")
        yield None
        return
    bar = None

    def on_case(d: dict) -> None:
        nonlocal bar
        if bar is None:  # the first case: the run's size is known
            bar = bar_class(total=d["total"], initial=d["done"] - 1, unit="case", dynamic_ncols=True)
        bar.update(d["done"] - bar.n)
        if d["failed"] or d["not_run"]:
            bar.set_postfix(failed=d["failed"], not_run=d["not_run"], refresh=False)

    try:
        yield on_case
    finally:
        if bar is not None:
            bar.close()
