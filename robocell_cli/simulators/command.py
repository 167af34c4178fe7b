"""The ``command`` simulator: an external program spoken to in JSON over stdin/stdout.

This is the bridge a Process Simulate plug-in, or any other simulator, implements.  For
every request robocell starts the program once, writes one JSON request to its stdin
(then closes it), and reads one JSON response from its stdout (up to the input limit);
the end of its stderr is kept and quoted in error messages.  The program runs in a process
group of its own, ended with the request, so nothing it starts lingers.  The protocol,
``robocell-sim/1``, is documented in ``docs/simulators.md``;
``examples/simulator_example.py`` implements it.

Requests (every one carries ``"protocol": "robocell-sim/1"`` and the cell as a dict,
``Cell.model_dump(mode="json", by_alias=True)``):

``{"request": "describe", "cell": ...}``
    -> ``{"measures_energy": bool, "name": str}``
``{"request": "measure", "cell": ..., "vertex": name, "speed": pct}``
    -> ``{"duration": s, "energy": J|null, "power_before": W|null, "power_after": W|null,
    "features": {name: value}}``
``{"request": "run", "cell": ..., "schedule": Schedule.to_dict()}``
    -> ``{"vertices": [{"name", "start", "duration", "energy", "wait_energy"}],
    "energy": J|null, "cycle_time": s, "collisions": [{"first", "first_phase", "second",
    "second_phase", "start", "end"}]}``

Any request may instead be answered ``{"error": "message"}``.  Responses are validated
strictly (unknown keys, missing keys, wrong types, NaN or infinite numbers, unknown vertex
names are all errors); every failure, including a crash, a hang past the timeout and output
that is not JSON, raises :class:`~robocell_cli.simulators.base.SimulatorError` with one line
per problem.
"""

from __future__ import annotations

import json
import math
import os
import select
import selectors
import shlex
import signal
import subprocess
import time
from collections.abc import Callable
from typing import Annotated, Any, Literal, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from robocell_cli.cell.model import Cell
from robocell_cli.io import INPUT_LIMIT_PHRASE, current_input_limit, size_text
from robocell_cli.schedule import Schedule
from robocell_cli.simulators.base import (
    Collision,
    Measurement,
    SimulatedVertex,
    SimulationResult,
    SimulatorError,
)

PROTOCOL = "robocell-sim/1"
"""Protocol identifier sent in every request."""

DEFAULT_TIMEOUT = 60.0
"""Seconds a program may take to answer one request."""

_STDERR_LINES = 20
"""How many trailing lines of the program's stderr an error message quotes."""

_STDERR_KEPT_BYTES = 4096
"""How much of the end of the program's stderr is kept for error messages, bytes (the rest
is read and dropped: a program that floods its stderr must not fill robocell's memory)."""

_TERM_GRACE = 1.0
"""Seconds the program's process group has to end on SIGTERM before SIGKILL."""

_DRAIN_SECONDS = 0.5
"""How long the pipes are read after the program's group was ended, at most, s."""

_READ_CHUNK = 65536
_WRITE_CHUNK = select.PIPE_BUF
"""A write of at most PIPE_BUF bytes to a pipe that ``select`` reports writable does not
block."""

# -- response models ------------------------------------------------------------------------

Finite = Annotated[float, Field(allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class _Response(BaseModel):
    """Base of the response models: strict types, unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", strict=True)


class DescribeResponse(_Response):
    """Answer to ``describe``."""

    measures_energy: bool
    name: str


class MeasureResponse(_Response):
    """Answer to ``measure``: s, J, W."""

    duration: Positive
    energy: NonNegative | None
    power_before: NonNegative | None
    power_after: NonNegative | None
    features: dict[str, Finite] = Field(default_factory=dict)


class VertexResponse(_Response):
    """One vertex of the answer to ``run``: s, J."""

    name: str
    start: Finite
    duration: NonNegative
    energy: NonNegative | None
    wait_energy: NonNegative | None


class CollisionResponse(_Response):
    """One collision of the answer to ``run``: two phases in contact during [start, end] s."""

    first: str
    first_phase: Literal["N", "M", "W"]
    second: str
    second_phase: Literal["N", "M", "W"]
    start: Finite
    end: Finite

    @model_validator(mode="after")
    def _ordered(self) -> CollisionResponse:
        if self.end < self.start:
            raise ValueError(f"end ({self.end} s) is before start ({self.start} s)")
        return self


class RunResponse(_Response):
    """Answer to ``run``."""

    vertices: list[VertexResponse]
    energy: NonNegative | None
    cycle_time: NonNegative
    collisions: list[CollisionResponse]


_R = TypeVar("_R", bound=_Response)


def _problem_text(err: Any) -> str:
    """One pydantic error as ``location: what is wrong``."""
    loc = ""
    for part in err["loc"]:
        loc += f"[{part}]" if isinstance(part, int) else (f".{part}" if loc else str(part))
    kind = err["type"]
    if kind == "missing":
        msg = "required key is missing"
    elif kind == "extra_forbidden":
        msg = "unknown key"
    else:
        msg = str(err["msg"]).removeprefix("Value error, ")
        if "input" in err and not isinstance(err["input"], dict | list):
            got = repr(err["input"])
            msg += f"; got {got if len(got) <= 60 else got[:57] + '...'}"
    return f"{loc or 'response'}: {msg}"


# -- the simulator --------------------------------------------------------------------------


class CommandSimulator:
    """A simulator that runs an external program per request (protocol ``robocell-sim/1``).

    Parameters
    ----------
    command
        The program and its arguments; a string is split like a shell command line
        (:func:`shlex.split`).
    timeout
        Seconds the program may take per request; past it the program (and its process
        group) is killed and :class:`SimulatorError` raised.

    Raises
    ------
    SimulatorError
        If the command is empty or cannot be split, or the timeout is not a positive number.
    """

    name = "command"

    def __init__(self, command: list[str] | str, timeout: float = DEFAULT_TIMEOUT) -> None:
        if isinstance(command, str):
            try:
                command = shlex.split(command)
            except ValueError as exc:
                raise SimulatorError(f"command simulator: cannot split program: {exc}") from None
        if not command:
            raise SimulatorError("command simulator: the program is empty")
        if not (isinstance(timeout, int | float) and math.isfinite(timeout) and timeout > 0):
            raise SimulatorError(
                f"command simulator: timeout must be a positive number of seconds, got {timeout!r}"
            )
        self.command: list[str] = list(command)
        self.timeout = float(timeout)
        self.program_name: str | None = None
        """The name the program gave in its last ``describe`` answer."""
        self._describe_cache: dict[str, DescribeResponse] = {}

    def __repr__(self) -> str:
        return f"CommandSimulator({self.command!r}, timeout={self.timeout:g})"

    @property
    def program(self) -> str:
        """The command line, quoted as a shell would need it."""
        return shlex.join(self.command)

    # -- the Simulator protocol ---------------------------------------------------------

    def describe(self, cell: Cell) -> DescribeResponse:
        """Ask the program what it is and whether it measures energy for ``cell``.

        The answer is cached per cell content.
        """
        cell_data = _cell_dict(cell)
        key = json.dumps(cell_data, sort_keys=True)
        if key not in self._describe_cache:
            answer = self._request("describe", {"cell": cell_data}, DescribeResponse)
            self._describe_cache[key] = answer
            self.program_name = answer.name
        return self._describe_cache[key]

    def measures_energy(self, cell: Cell) -> bool:
        """Whether :meth:`measure` returns energies for this cell (asks ``describe``)."""
        return self.describe(cell).measures_energy

    def measure(self, cell: Cell, vertex: str, speed: float) -> Measurement:
        """Simulate vertex ``vertex`` alone at joint-speed limit ``speed`` (%).

        Raises
        ------
        SimulatorError
            If the vertex is not in the cell, or the program fails or answers badly.
        """
        if vertex not in cell.vertex_robot():
            raise SimulatorError(f"vertex {vertex!r} is not in cell {cell.name!r}")
        answer = self._request(
            "measure",
            {"cell": _cell_dict(cell), "vertex": vertex, "speed": float(speed)},
            MeasureResponse,
        )
        return Measurement(
            vertex=vertex,
            speed=float(speed),
            duration=answer.duration,
            energy=answer.energy,
            power_before=answer.power_before,
            power_after=answer.power_after,
            features=dict(answer.features),
        )

    def run(self, cell: Cell, schedule: Schedule) -> SimulationResult:
        """Run a whole schedule in the program and report what happened.

        The vertices come back in cell order; the program must report every scheduled
        vertex once and name only vertices of the cell.

        Raises
        ------
        SimulatorError
            If the program fails, or answers badly (including unknown, repeated or missing
            vertex names).
        """
        order = {v.name: k for k, (_, _, _, v) in enumerate(cell.iter_vertices())}
        scheduled = [v.name for robot in schedule.robots for v in robot.vertices]
        answer = self._request(
            "run",
            {"cell": _cell_dict(cell), "schedule": schedule.to_dict()},
            RunResponse,
            check=lambda answer: _run_problems(answer, order, scheduled),
        )
        vertices = sorted(answer.vertices, key=lambda v: order[v.name])
        return SimulationResult(
            vertices=tuple(
                SimulatedVertex(v.name, v.start, v.duration, v.energy, v.wait_energy)
                for v in vertices
            ),
            energy=answer.energy,
            cycle_time=answer.cycle_time,
            collisions=tuple(
                Collision(c.first, c.first_phase, c.second, c.second_phase, c.start, c.end)
                for c in answer.collisions
            ),
        )

    # -- talking to the program ---------------------------------------------------------

    def _request(
        self,
        request: str,
        body: dict[str, Any],
        model: type[_R],
        check: Callable[[_R], list[str]] | None = None,
    ) -> _R:
        """Send one request in a fresh process and validate its answer.

        Parameters
        ----------
        request, body
            The request's name and its other keys.
        model
            What the answer must be.
        check
            Further checks of the validated answer; returns its problems, one per line.
        """
        payload = {"protocol": PROTOCOL, "request": request, **body}
        try:
            data = json.dumps(payload, allow_nan=False).encode("utf-8")
        except ValueError as exc:
            raise SimulatorError(f"cannot encode the {request!r} request as JSON: {exc}") from None
        returncode, stdout, stderr = self._execute(request, data)
        response, parse_problem = _parse(stdout)
        error = _error_message(response)
        if returncode != 0:
            what = "was killed by signal" if returncode < 0 else "exited with status"
            lines = [
                f"simulator program `{self.program}` {what} {abs(returncode)} "
                f"on request {request!r}"
            ]
            if error is not None:
                lines.append(f"  error: {error}")
            raise SimulatorError("\n".join(lines + _stderr_lines(stderr)))
        if error is not None:
            head = (
                f"simulator program `{self.program}` reported an error on request "
                f"{request!r}: {error}"
            )
            raise SimulatorError("\n".join([head, *_stderr_lines(stderr)]))
        if parse_problem is not None:
            raise self._invalid(request, [parse_problem], stderr)
        if not isinstance(response, dict):
            raise self._invalid(
                request, [f"response: expected a JSON object, got {_json_type(response)}"], stderr
            )
        try:
            answer = model.model_validate(response)
        except ValidationError as exc:
            raise self._invalid(
                request, [_problem_text(err) for err in exc.errors()], stderr
            ) from None
        problems = check(answer) if check is not None else []
        if problems:
            raise self._invalid(request, problems, stderr)
        return answer

    def _execute(self, request: str, data: bytes) -> tuple[int, str, str]:
        """Run the program once with ``data`` on stdin; ``(exit status, stdout, stderr)``.

        The program runs in a session of its own (POSIX), and its whole process group is
        ended when the request ends, however it ends (answered, timed out, refused or
        interrupted: :func:`_end_group`), so nothing it started lingers.  Its stdout is read
        up to the input limit (:func:`~robocell_cli.io.current_input_limit`) and only the
        last :data:`_STDERR_KEPT_BYTES` of its stderr are kept, so a program that floods
        either cannot exhaust robocell's memory.
        """
        posix = os.name == "posix"
        try:
            proc = subprocess.Popen(
                self.command,
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                start_new_session=posix,
            )
        except OSError as exc:
            raise SimulatorError(
                f"cannot start simulator program `{self.program}`: {exc.strerror or exc}"
            ) from None
        if not posix:  # no process groups, no select on pipes: the plain exchange
            return self._communicate(proc, request, data)
        limit = current_input_limit()
        exchange = _Exchange(proc, data, limit)
        try:
            finished = exchange.run(time.monotonic() + self.timeout)
        finally:
            _end_group(proc)
            exchange.drain_stderr()
        stderr = exchange.stderr_text()
        if exchange.stdout_overflow:
            raise self._invalid(
                request,
                [f"response: stdout is {INPUT_LIMIT_PHRASE}, {size_text(limit)}"],
                stderr,
            )
        if not finished:
            raise SimulatorError(
                "\n".join(
                    [
                        f"simulator program `{self.program}` did not answer request "
                        f"{request!r} within {self.timeout:g} s and was killed",
                        *_stderr_lines(stderr),
                    ]
                )
            )
        assert proc.returncode is not None  # reaped by _end_group
        return proc.returncode, exchange.stdout.decode("utf-8", errors="replace"), stderr

    def _communicate(
        self, proc: subprocess.Popen[bytes], request: str, data: bytes
    ) -> tuple[int, str, str]:
        """The exchange where there are no process groups (Windows): unbounded reads."""
        try:
            out, err = proc.communicate(data, timeout=self.timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            _, late = proc.communicate()
            raise SimulatorError(
                "\n".join(
                    [
                        f"simulator program `{self.program}` did not answer request "
                        f"{request!r} within {self.timeout:g} s and was killed",
                        *_stderr_lines(late.decode("utf-8", errors="replace")),
                    ]
                )
            ) from None
        except BaseException:
            proc.kill()
            proc.wait()
            raise
        return (
            proc.returncode,
            out.decode("utf-8", errors="replace"),
            err.decode("utf-8", errors="replace"),
        )

    def _invalid(self, request: str, problems: list[str], stderr: str = "") -> SimulatorError:
        """The error for a response that is not what ``request`` asks for."""
        head = f"simulator program `{self.program}` gave an invalid response to {request!r}:"
        lines = [head, *(f"  {p}" for p in problems), *_stderr_lines(stderr)]
        return SimulatorError("\n".join(lines))


# -- the exchange with one program ----------------------------------------------------------


class _Exchange:
    """The pipes of one program run: the request written, stdout read up to ``limit``
    bytes, the tail of stderr kept (POSIX: ``select`` on the pipes)."""

    def __init__(self, proc: subprocess.Popen[bytes], data: bytes, limit: int) -> None:
        assert proc.stdin is not None and proc.stdout is not None and proc.stderr is not None
        self.proc = proc
        self.limit = limit
        self.stdout = bytearray()
        self.stdout_overflow = False
        self._stderr = bytearray()
        self._stderr_cut = False
        self._pending = memoryview(data)
        self._selector = selectors.DefaultSelector()
        if data:
            self._selector.register(proc.stdin, selectors.EVENT_WRITE)
        else:
            proc.stdin.close()
        self._selector.register(proc.stdout, selectors.EVENT_READ)
        self._selector.register(proc.stderr, selectors.EVENT_READ)

    def run(self, deadline: float) -> bool:
        """Exchange until the program has exited and its pipes are drained, or stdout
        overflows; ``False`` if ``deadline`` (:func:`time.monotonic`) came first.

        A child the program left running may hold the pipes open: once the program itself
        has exited, what is already in them is read and the exchange ends.
        """
        while self._selector.get_map():
            exited = _has_exited(self.proc)
            now = time.monotonic()
            if now >= deadline:
                return False
            events = self._selector.select(0.0 if exited else min(deadline - now, 0.05))
            if exited and not events:
                return True
            for key, _ in events:
                self._handle(key)
            if self.stdout_overflow:
                return True
        return True

    def drain_stderr(self) -> None:
        """Read what is left in the pipes without waiting (the program is gone by now: its
        last words on stderr, e.g. after a timeout), for at most :data:`_DRAIN_SECONDS`."""
        until = time.monotonic() + _DRAIN_SECONDS
        while self._selector.get_map() and time.monotonic() < until:
            events = self._selector.select(0.0)
            if not events:
                break
            for key, _ in events:
                self._handle(key)
        self._selector.close()
        for stream in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
            if stream is not None and not stream.closed:
                stream.close()

    def stderr_text(self) -> str:
        """The kept tail of stderr; a line cut by the tail is left out."""
        text = self._stderr.decode("utf-8", errors="replace")
        if self._stderr_cut:
            text = text.partition("\n")[2]
        return text

    def _handle(self, key: selectors.SelectorKey) -> None:
        if key.fileobj is self.proc.stdin:
            try:
                written = os.write(key.fd, self._pending[:_WRITE_CHUNK])
            except BrokenPipeError:  # the program stopped reading: its answer decides
                written = len(self._pending)
            self._pending = self._pending[written:]
            if not self._pending:
                self._selector.unregister(key.fileobj)
                key.fileobj.close()
            return
        self._read(key)

    def _read(self, key: selectors.SelectorKey) -> None:
        chunk = os.read(key.fd, _READ_CHUNK)
        if not chunk:
            self._selector.unregister(key.fileobj)
            return
        if key.fileobj is self.proc.stdout:
            self.stdout += chunk
            if len(self.stdout) > self.limit:
                self.stdout_overflow = True
                del self.stdout[self.limit :]
            return
        self._stderr += chunk
        if len(self._stderr) > 2 * _STDERR_KEPT_BYTES:  # trimmed now and then, not per read
            del self._stderr[:-_STDERR_KEPT_BYTES]
            self._stderr_cut = True


def _has_exited(proc: subprocess.Popen[bytes]) -> bool:
    """Whether the program has exited, without reaping it: while it is a zombie its pid,
    which is its process group's id, cannot be reused, so the group can still be
    signalled safely."""
    if proc.returncode is not None:
        return True
    waitid = getattr(os, "waitid", None)
    if waitid is None:  # macOS: reaped here; Linux keeps a pid that is a group's id unused
        return proc.poll() is not None
    try:
        return waitid(os.P_PID, proc.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT) is not None
    except ChildProcessError:
        return True


def _signal_group(pgid: int, signum: int) -> bool:
    """Send ``signum`` to process group ``pgid``; ``False`` if the group is gone."""
    try:
        os.killpg(pgid, signum)
    except ProcessLookupError:
        return False
    except PermissionError:  # a member changed its user: the rest still get it
        return True
    return True


def _group_alive(pgid: int) -> bool:
    """Whether process group ``pgid`` has a member that has not exited.

    A member that exited after its parent stays a zombie until init reaps it (in some
    containers never), and ``killpg(pgid, 0)`` still finds it; where ``/proc`` shows the
    members' states, zombies do not count.
    """
    if not _signal_group(pgid, 0):
        return False
    if not os.path.exists("/proc/self/stat"):
        return True
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            with open(os.path.join(entry.path, "stat")) as stat:
                # "pid (comm) state ppid pgrp ...": comm may hold spaces and parentheses
                fields = stat.read().rpartition(")")[2].split()
        except OSError:  # ended meanwhile
            continue
        if len(fields) > 2 and int(fields[2]) == pgid and fields[0] not in ("Z", "X"):
            return True
    return False


def _end_group(proc: subprocess.Popen[bytes]) -> None:
    """End the program's process group: SIGTERM, then SIGKILL after :data:`_TERM_GRACE`
    s to whatever is left; the program itself is reaped.  A second interrupt meanwhile
    goes straight to SIGKILL."""
    pgid = proc.pid  # the program leads its own session and group (start_new_session)
    try:
        if _signal_group(pgid, signal.SIGTERM):
            deadline = time.monotonic() + _TERM_GRACE
            while time.monotonic() < deadline:
                # the group is gone once the program is reaped and no member is left
                if proc.poll() is not None and not _group_alive(pgid):
                    return
                time.sleep(0.01)
            _signal_group(pgid, signal.SIGKILL)
    except BaseException:
        _signal_group(pgid, signal.SIGKILL)
        proc.wait()
        raise
    finally:
        proc.wait()


# -- helpers --------------------------------------------------------------------------------


def _cell_dict(cell: Cell) -> dict[str, Any]:
    """The cell as sent in requests."""
    return cell.model_dump(mode="json", by_alias=True)


def _run_problems(answer: RunResponse, order: dict[str, int], scheduled: list[str]) -> list[str]:
    """Vertex names in a ``run`` answer that are unknown, repeated or missing."""
    problems: list[str] = []
    seen: set[str] = set()
    for k, v in enumerate(answer.vertices):
        if v.name not in order:
            problems.append(f"vertices[{k}].name: unknown vertex {v.name!r}")
        elif v.name in seen:
            problems.append(f"vertices[{k}].name: vertex {v.name!r} reported twice")
        seen.add(v.name)
    missing = [name for name in scheduled if name in order and name not in seen]
    if missing:
        problems.append(f"vertices: scheduled vertices not reported: {', '.join(missing)}")
    for k, c in enumerate(answer.collisions):
        for key, name in (("first", c.first), ("second", c.second)):
            if name not in order:
                problems.append(f"collisions[{k}].{key}: unknown vertex {name!r}")
    return problems


def _parse(stdout: str) -> tuple[Any, str | None]:
    """``(parsed JSON, None)``, or ``(None, problem)`` when stdout is not one JSON document."""
    text = stdout.strip()
    if not text:
        return None, "response: the program printed nothing on stdout"
    try:
        # NaN and Infinity are let through here and rejected, located, by the models
        return json.loads(text), None
    except json.JSONDecodeError as exc:
        head = text[:60] + ("..." if len(text) > 60 else "")
        where = f"line {exc.lineno} column {exc.colno}"
        return None, f"response: not JSON ({exc.msg} at {where}): {head!r}"


def _error_message(response: Any) -> str | None:
    """The message of an ``{"error": ...}`` response, else ``None``."""
    if isinstance(response, dict) and "error" in response:
        message = response["error"]
        return message if isinstance(message, str) else json.dumps(message)
    return None


def _json_type(value: Any) -> str:
    if isinstance(value, list):
        return "an array"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, bool):
        return "a boolean"
    if value is None:
        return "null"
    return "a number"


def _stderr_lines(stderr: str) -> list[str]:
    """The tail of the program's stderr, indented, headed ``stderr:``; ``[]`` if empty."""
    lines = [line for line in stderr.rstrip().splitlines() if line.strip()]
    if not lines:
        return []
    tail = lines[-_STDERR_LINES:]
    head = "  stderr:" if len(tail) == len(lines) else f"  stderr (last {len(tail)} lines):"
    return [head, *(f"    {line}" for line in tail)]


def factory(options: dict[str, str]) -> CommandSimulator:
    """Build a :class:`CommandSimulator` from string options.

    Parameters
    ----------
    options
        ``program`` (required): the command line, split with :func:`shlex.split`;
        ``timeout`` (optional): seconds per request, default 60.

    Raises
    ------
    SimulatorError
        On a missing program, an unknown option or a timeout that is not a positive number.
    """
    unknown = sorted(set(options) - {"program", "timeout"})
    if unknown:
        raise SimulatorError(
            f"command simulator: unknown option(s) {', '.join(unknown)}; allowed: program, timeout"
        )
    program = options.get("program")
    if not program or not program.strip():
        raise SimulatorError(
            "command simulator: give the program to run, e.g. program='python my_sim.py'"
        )
    timeout = DEFAULT_TIMEOUT
    if "timeout" in options:
        try:
            timeout = float(options["timeout"])
        except ValueError:
            raise SimulatorError(
                f"command simulator: timeout must be a number of seconds, "
                f"got {options['timeout']!r}"
            ) from None
    return CommandSimulator(program, timeout=timeout)
