"""Progress lines reach the real stderr from inside a solve, whose output is silenced
(milp/backends.write_stderr; the anytime solve reports from its solving threads)."""

from __future__ import annotations


def test_a_line_written_inside_a_silenced_solve_reaches_the_real_stderr() -> None:
    """A solver's output is silenced by pointing descriptor 2 at /dev/null; a progress line
    from inside the solve (write_stderr) still reaches the process's stderr, and a plain
    write to descriptor 2 there does not."""
    import subprocess
    import sys

    code = (
        "import os\n"
        "from robocell_cli.milp.backends import silenced_output, write_stderr\n"
        "with silenced_output():\n"
        "    os.write(2, b'solver noise\\n')\n"
        "    write_stderr('progress line\\n')\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stderr == "progress line\n"
