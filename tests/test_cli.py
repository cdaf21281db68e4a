from tests.conftest import run_cli


def test_help_lists_every_subcommand_with_a_description():
    result = run_cli("--help")
    assert result.returncode == 0
    from haisor_bench.cli import COMMANDS

    text = " ".join(result.stdout.split())  # argparse wraps long lines
    for name, description, _ in COMMANDS:
        assert f"{name} {description}" in text


def test_unknown_subcommand_is_bad_input():
    result = run_cli("frobnicate")
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "invalid choice" in result.stderr


def test_output_into_a_closed_pipe_ends_quietly():
    import subprocess
    import sys

    from tests.conftest import REPO

    listing = subprocess.Popen([sys.executable, "-m", "haisor_bench", "assets", "list"], cwd=REPO,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    listing.stdout.close()  # the reader (``| head``) has gone before the first line
    assert listing.stderr.read() == b""
    assert listing.wait() == 141
