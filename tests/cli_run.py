"""Run the ``boringbar`` command in-process, as the CLI tests do."""

from boringbar.cli import main


def run(capsys, *argv) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``boringbar ARGV``; a traceback on stderr fails the test."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def refused(capsys, *argv) -> str:
    """The one stderr line of a refused command (exit code 2)."""
    code, _, err = run(capsys, *argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]
