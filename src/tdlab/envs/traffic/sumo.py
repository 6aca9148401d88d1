"""SUMO plumbing: where the binaries are, libsumo or TraCI, and one simulation's lifetime.

SUMO comes from the ``eclipse-sumo`` wheel (the ``marl`` extra), which puts the
binaries under ``site-packages/sumo/bin``. :func:`sumo_home` finds that folder and
sets ``SUMO_HOME`` to it when the user has not set it, so nobody has to.

Two ways to drive a simulation, one interface (:class:`Simulation`):

* **libsumo** runs SUMO inside this Python process: no sockets, 2-3x faster
  than TraCI with the env's subscriptions (``benchmarks/traffic_throughput.py``;
  SUMO's docs say up to 10x for call-heavy clients), but only one simulation
  per process (it is a C++
  library with global state).
* **TraCI** runs ``sumo`` as a child process and talks to it over a local
  socket; any number of simulations can share a process.

``backend="auto"`` takes libsumo when no other simulation in this process holds
it and TraCI otherwise, so two envs in one process (PettingZoo's seed test does
that) just work. A TraCI child that dies (killed, crashed) turns the next call
into one :class:`SimulationDied` sentence, and :meth:`Simulation.close` always
reaps the child so no zombie ``sumo`` is left behind.

Implementation details that matter:

* libsumo prints a warning about the installed pyarrow version on import (it
  only matters for SUMO's parquet output, which tdlab does not use); the
  import runs with Python's stdout captured and everything but that warning is
  passed on.
* The TraCI child is started by tdlab (not ``traci.start``) so that tdlab owns
  the ``Popen`` handle, connects without traci's "Retrying in 1 seconds"
  prints, and can kill and reap the child whatever state the socket is in.
"""

from __future__ import annotations

import contextlib
import io
import os
import socket
import subprocess
import sys
import time
import weakref
from pathlib import Path
from typing import Any

from tdlab.errors import ConfigError, SimulationDied

#: The one-sentence fix named by every "SUMO is missing" error.
INSTALL_HINT = (
    "install it with pip install 'tdlab[marl]' (the eclipse-sumo, libsumo and traci wheels)"
)

BACKENDS = ("auto", "libsumo", "traci")


def sumo_home() -> Path:
    """The SUMO installation of the ``eclipse-sumo`` wheel; sets ``SUMO_HOME`` if unset.

    A ``SUMO_HOME`` that the user set and that exists is kept (a system SUMO
    keeps working); otherwise the wheel's folder is used and put in the
    environment, where sumolib, traci and SUMO itself look for it.

    Raises:
        ConfigError: when the wheel is not installed.
    """
    try:
        import sumo  # the eclipse-sumo wheel
    except ImportError:
        sumo = None
    home = getattr(sumo, "SUMO_HOME", None)
    if home is None or not (Path(home) / "bin").is_dir():
        raise ConfigError(f"SUMO is not installed in this Python environment; {INSTALL_HINT}.")
    current = os.environ.get("SUMO_HOME")
    if not current or not Path(current).is_dir():
        os.environ["SUMO_HOME"] = str(home)
    return Path(home)


def sumo_binary(name: str = "sumo") -> str:
    """The path of one of SUMO's programs (``sumo``, ``netgenerate``, ...) from the wheel."""
    path = sumo_home() / "bin" / name
    if sys.platform == "win32":  # pragma: no cover - the wheels name them .exe there
        path = path.with_suffix(".exe")
    if not path.exists():
        raise ConfigError(f"SUMO's program {name!r} is missing from {path.parent}; {INSTALL_HINT}.")
    return str(path)


def import_traci() -> Any:
    """The ``traci`` module (pure-Python TraCI client)."""
    sumo_home()
    try:
        import traci
    except ImportError as e:
        raise ConfigError(f"SUMO's traci client cannot be imported ({e}); {INSTALL_HINT}.") from e
    return traci


_PYARROW_WARNING = ("Warning! pyarrow is installed with version", " Try to uninstall pyarrow")


def import_libsumo() -> Any:
    """The ``libsumo`` module, imported without its pyarrow-version warning on stdout."""
    if "libsumo" in sys.modules:
        return sys.modules["libsumo"]
    import_traci()  # first, so traci's own import never sees libsumo half-imported
    captured = io.StringIO()
    try:
        with contextlib.redirect_stdout(captured):
            import libsumo
    except ImportError as e:
        raise ConfigError(f"SUMO's libsumo cannot be imported ({e}); {INSTALL_HINT}.") from e
    finally:
        for line in captured.getvalue().splitlines():
            if not line.startswith(_PYARROW_WARNING):
                print(line)
    return libsumo


# The Simulation that holds libsumo in this process, if any (libsumo is global state).
_libsumo_owner: weakref.ref[Simulation] | None = None


def libsumo_in_use() -> bool:
    """Whether a live :class:`Simulation` of this process runs on libsumo."""
    owner = _libsumo_owner() if _libsumo_owner is not None else None
    return owner is not None and owner.is_running


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("localhost", 0))
        return int(s.getsockname()[1])


def _reap(proc: subprocess.Popen[bytes] | None) -> None:
    """Kill ``proc`` if it still runs and wait for it, so it is never left a zombie."""
    if proc is None:
        return
    if proc.poll() is None:
        proc.kill()
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(timeout=10)


class Simulation:
    """One running SUMO simulation, through libsumo or TraCI, with the same calls either way.

    ``api`` is the module (libsumo) or connection (TraCI) whose domains
    (``api.lane``, ``api.trafficlight``, ``api.simulation``, ``api.vehicle``)
    the env calls; :meth:`step` advances the clock and turns a dead simulation
    into :class:`SimulationDied`.

    Args:
        args: SUMO's command line after the program name (``-n net.xml -r ...``).
        backend: ``"auto"`` (libsumo unless another simulation in this process
            holds it, then TraCI), ``"libsumo"`` or ``"traci"``.
        error_log: a file SUMO writes its errors to; its last lines are quoted
            when SUMO fails to start or dies.
    """

    def __init__(
        self, args: list[str], backend: str = "auto", error_log: str | None = None
    ) -> None:
        global _libsumo_owner
        if backend not in BACKENDS:
            raise ConfigError(
                f"backend={backend!r} is not a SUMO backend; use one of {', '.join(BACKENDS)}."
            )
        if backend == "libsumo" and libsumo_in_use():
            raise ConfigError(
                "backend='libsumo' but another simulation of this process already runs on libsumo "
                "(it allows one per process); close that env first or pass backend='traci'."
            )
        if backend == "auto":
            backend = "traci" if libsumo_in_use() else "libsumo"
        self.backend = backend
        self._error_log = error_log
        self._proc: subprocess.Popen[bytes] | None = None
        self._finalizer: weakref.finalize | None = None
        self.api: Any = None
        if error_log is not None:
            args = [*args, "--error-log", error_log]
        if backend == "libsumo":
            libsumo = import_libsumo()
            if libsumo.simulation.isLoaded():  # left running by an env dropped without close()
                with contextlib.suppress(Exception):
                    libsumo.close()
            try:
                libsumo.start([sumo_binary("sumo"), *args])
            except libsumo.TraCIException as e:
                why = self._why(e)
                raise SimulationDied(f"SUMO could not start: {why}.", why) from None
            self.api = libsumo
            _libsumo_owner = weakref.ref(self)
        else:
            self._start_traci(args)

    # ------------------------------------------------------------------ traci
    def _start_traci(self, args: list[str], timeout: float = 30.0) -> None:
        traci = import_traci()
        port = _free_port()
        self._proc = subprocess.Popen(
            [sumo_binary("sumo"), *args, "--remote-port", str(port)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        # Reap the child even when the owner is garbage-collected without close().
        self._finalizer = weakref.finalize(self, _reap, self._proc)
        deadline = time.monotonic() + timeout
        while True:
            try:
                # numRetries=0: one try, no prints; the loop below does the waiting.
                self.api = traci.connect(port, numRetries=0, proc=self._proc)
                return
            except (traci.exceptions.FatalTraCIError, traci.exceptions.TraCIException, OSError):
                if self._proc.poll() is not None or time.monotonic() > deadline:
                    code = self._proc.poll()
                    self._kill()
                    why = self._why(None)
                    raise SimulationDied(
                        f"SUMO could not start (exit status {code}): {why}.", why
                    ) from None
                time.sleep(0.02)

    # ------------------------------------------------------------------ running
    @property
    def pid(self) -> int | None:
        """The process id of the ``sumo`` child (TraCI), or ``None`` (libsumo runs in this process)."""
        return self._proc.pid if self._proc is not None else None

    @property
    def is_running(self) -> bool:
        """Whether this simulation is started and not closed."""
        return self.api is not None

    def _dead_errors(self) -> tuple[type[BaseException], ...]:
        traci = import_traci()
        errors: list[type[BaseException]] = [traci.exceptions.FatalTraCIError, OSError]
        if self.backend == "libsumo":
            errors.append(self.api.FatalTraCIError)
        return tuple(errors)

    def call(self, fn: Any, *args: Any, stepping: bool = False) -> Any:
        """``fn(*args)`` with a dead or failed SUMO turned into :class:`SimulationDied`.

        ``stepping``: ``fn`` advances the clock, so any SUMO error in it (libsumo
        raises TraCIException for a simulation error) ends the simulation too.
        """
        if self.api is None:
            raise SimulationDied("the SUMO simulation is closed; call reset() to start a new one.")
        errors = self._dead_errors()
        if stepping and self.backend == "libsumo":
            errors = (*errors, self.api.TraCIException)
        try:
            return fn(*args)
        except errors as e:
            pid = f" (pid {self._proc.pid})" if self._proc is not None else ""
            status = self._proc.poll() if self._proc is not None else None
            exited = f", exit status {status}" if status is not None else ""
            self.close()
            why = self._why(e)
            raise SimulationDied(
                f"the SUMO simulation{pid}{exited} stopped during the episode: {why}; "
                "the episode ends here, and reset() starts a fresh simulation.",
                why,
            ) from None

    def step(self, until: float) -> None:
        """Advance the simulation to simulated second ``until``."""
        self.call(self.api.simulationStep, until, stepping=True)

    def close(self) -> None:
        """Stop the simulation (flushing SUMO's outputs) and reap its process; safe to call twice."""
        global _libsumo_owner
        api, self.api = self.api, None
        if self.backend == "libsumo":
            if api is not None:
                with contextlib.suppress(Exception):
                    api.close()
            if _libsumo_owner is not None and _libsumo_owner() is self:
                _libsumo_owner = None
            return
        if api is not None:
            # A clean close makes SUMO write its outputs; a dead socket just raises.
            with contextlib.suppress(Exception):
                api.close(wait=False)
        if self._proc is not None and self._proc.poll() is None and api is not None:
            with contextlib.suppress(subprocess.TimeoutExpired):
                self._proc.wait(timeout=10)
        self._kill()

    def _kill(self) -> None:
        _reap(self._proc)
        if self._finalizer is not None:
            self._finalizer.detach()

    def _why(self, err: BaseException | None) -> str:
        """The reason to quote: SUMO's errors from its error log, else the exception's text, on one line."""
        text = ""
        if self._error_log and os.path.exists(self._error_log):
            with open(self._error_log, encoding="utf-8", errors="replace") as f:
                text = _errors_of(f.read())
        if not text and err is not None:
            text = "; ".join(ln.strip().rstrip(".") for ln in str(err).splitlines() if ln.strip())
        return (text or (type(err).__name__ if err is not None else "no error message")).rstrip(".")


def _errors_of(log: str) -> str:
    """SUMO's error messages in ``log`` ("Error: ..." and its indented continuation lines), on one line."""
    parts: list[str] = []
    taking = False
    for line in log.splitlines():
        if line.startswith("Error: "):
            parts.append(line.removeprefix("Error: ").strip())
            taking = True
        elif taking and line.startswith((" ", "\t")) and line.strip():
            parts.append(line.strip())
        else:
            taking = False
    if not parts and log.strip() and not log.strip().startswith("Quitting"):
        parts = [" ".join(log.split())]
    return "; ".join(p.rstrip(".") for p in parts)
