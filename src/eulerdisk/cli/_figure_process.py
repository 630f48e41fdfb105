"""The figures of ``eulerdisk run`` drawn in a second process, beside the run.

A fresh ``eulerdisk run`` spends most of its time outside the integration importing libraries
and drawing: matplotlib's import and the 8 figures are as long as numba's import, the kernels'
loading and the NetCDF together. On a machine with two cores they need not wait for each other.
:class:`FigureProcess` forks, before the run starts, a child that imports matplotlib while the
parent imports numba and integrates; the parent sends the :class:`~eulerdisk.Result` (its
numpy columns: neither process imports xarray) once it has it and writes ``result.nc`` while
the child draws.

The child is the parent's copy (``fork``, before any thread or numba is started), so it draws
with the same code; it ignores SIGINT (a Ctrl-C reaches the whole process group: the parent
decides) and turns SIGTERM into the KeyboardInterrupt that the atomic writers clean up after.
It reports back the paths written, or the ``OSError`` (errno, message, file) that the parent
raises in its place, so that a figure that cannot be written is reported as before. Where
``fork`` is not available (not Linux), is not safe (another thread runs) or fails, :func:`start`
returns None and the parent draws the figures itself.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from pathlib import Path

#: the longest the parent waits for the figures (drawing costs the same for any sample count:
#: about a second); then it stops the child and draws them itself
WAIT_LIMIT_S = 300.0


def _child(conn) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def term(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, term)
    try:
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.figure  # noqa: F401
        import tsdownsample  # noqa: F401

        from eulerdisk.analysis import plots

        msg = conn.recv()
        if msg is None:  # the parent has nothing to draw
            return
        result, folder = msg
        try:
            paths = plots.write_figures(result, folder)
        except KeyboardInterrupt:  # SIGTERM (the parent stopping it), or an interrupt of the drawing
            with contextlib.suppress(OSError):
                conn.send(("interrupted", None, None, None))
            return
        except OSError as e:
            conn.send(("oserror", e.errno, e.strerror or str(e), e.filename))
            return
        except Exception as e:  # noqa: BLE001 (reported to the parent, which raises it)
            conn.send(("error", f"{type(e).__name__}: {e}", None, None))
            return
        conn.send(("ok", [str(p) for p in paths], None, None))
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        return
    finally:
        conn.close()


class FigureProcess:
    """A forked child that draws the run's figures (see the module's docstring)."""

    def __init__(self, proc, conn):
        self.proc = proc
        self.conn = conn
        self.sent = False
        self.waited = False
        self.folder: Path | None = None

    def submit(self, result, folder: Path) -> None:
        """Send ``result`` to the child, which starts drawing its figures into ``folder``."""
        try:
            self.conn.send((result, Path(folder)))
        except (BrokenPipeError, OSError) as e:
            raise RuntimeError(f"the figure process ended without drawing (before the result: {e})") from None
        self.sent = True
        self.folder = Path(folder)

    def wait(self) -> list[Path]:
        """The paths the child wrote, once it is done.

        Raises the child's ``OSError`` (a figure that could not be written), KeyboardInterrupt if
        its drawing was interrupted, or RuntimeError if it failed otherwise or died."""
        self.waited = True
        try:
            if not self.conn.poll(WAIT_LIMIT_S):
                raise EOFError(f"no answer in {WAIT_LIMIT_S:g} s")
            kind, a, b, c = self.conn.recv()
        except (EOFError, BrokenPipeError, OSError) as e:
            raise RuntimeError(f"the figure process ended without drawing ({e or type(e).__name__})") from None
        finally:
            self.proc.join(timeout=5)
        if kind == "ok":
            return [Path(p) for p in a]
        if kind == "oserror":
            raise OSError(a, b, c)
        if kind == "interrupted":
            raise KeyboardInterrupt
        raise RuntimeError(f"drawing the figures failed: {a}")

    def cancel(self) -> None:
        """Stop the child if it is still running (the parent has no result, was interrupted, or
        could not write result.nc): it cleans up any figure it was writing and exits. Figures it
        drew for a run whose outputs then failed are removed: the figures come after result.nc,
        as when they are drawn in the parent."""
        drawn_unclaimed = self.sent and not self.waited
        if self.proc.is_alive():
            if not self.sent:
                try:
                    self.conn.send(None)
                except (BrokenPipeError, OSError):
                    pass
            else:
                self.proc.terminate()  # SIGTERM: the child's KeyboardInterrupt
            self.proc.join(timeout=10)
            if self.proc.is_alive():
                self.proc.kill()
                self.proc.join()
        self.conn.close()
        if drawn_unclaimed and self.folder is not None and self.folder.is_dir():
            import shutil

            shutil.rmtree(self.folder, ignore_errors=True)


def start() -> FigureProcess | None:
    """Fork the figure process, or None: draw in this process (not Linux, one core, another
    thread running, ``EULERDISK_FIGURES_IN_PROCESS`` set, or the fork failed)."""
    if not sys.platform.startswith("linux") or (os.cpu_count() or 1) < 2:
        return None
    if os.environ.get("EULERDISK_FIGURES_IN_PROCESS"):
        return None
    import threading

    if threading.active_count() > 1:  # a fork copies no thread but their locks: only from a lone thread
        return None
    import multiprocessing

    sys.stdout.flush()  # nothing buffered is written twice
    sys.stderr.flush()
    try:
        ctx = multiprocessing.get_context("fork")
        parent_conn, child_conn = ctx.Pipe()
        proc = ctx.Process(target=_child, args=(child_conn,), name="eulerdisk-figures", daemon=True)
        proc.start()
    except (OSError, ValueError):
        return None
    child_conn.close()
    return FigureProcess(proc, parent_conn)
