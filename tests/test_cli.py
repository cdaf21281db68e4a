from tests.conftest import run_cli


def test_help_lists_every_subcommand_with_a_description():
    result = run_cli("--help")
    assert result.returncode == 0
    from haisor_bench.cli import COMMANDS

    text = " ".join(result.stdout.split())  # argparse wraps long lines
    for name, description, _, _ in COMMANDS:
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


def _parsers():
    """(name, parser, its examples) of every subcommand, assets action and train model."""
    import argparse
    import shlex

    from haisor_bench.cli import COMMANDS, build_parser
    from haisor_bench.bench.training import model_parser
    from haisor_bench.training import available_trainers, load_trainer

    top = build_parser()
    commands = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction)).choices
    for name, *_, lines in COMMANDS:
        yield name, commands[name], [shlex.split(line) for line in lines]
    actions = next(a for a in commands["assets"]._actions if isinstance(a, argparse._SubParsersAction)).choices
    for name, parser in actions.items():
        yield f"assets {name}", parser, [shlex.split(line.split("python -m haisor_bench ")[1])
                                          for line in parser.epilog.splitlines()[1:]]
    for name in available_trainers():
        trainer = load_trainer(name)()
        yield f"train {name}", model_parser(name, trainer), [shlex.split(line) for line in trainer.examples]


def test_every_help_has_examples_that_parse_and_every_option_says_what_it_does():
    import argparse

    from haisor_bench.cli import build_parser
    from haisor_bench.bench.training import model_parser
    from haisor_bench.training import load_trainer

    top = build_parser()
    for name, parser, lines in _parsers():
        assert lines and parser.epilog.startswith("examples:"), name
        for action in parser._actions:
            if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)) or action.help == argparse.SUPPRESS:
                continue
            assert action.help, (name, action.dest)
            if action.option_strings and not action.required and action.default not in (None, False):
                assert "default" in action.help, (name, action.option_strings)
        for argv in lines:
            args = top.parse_args(argv)  # an example that does not parse raises InputError
            if argv[0] == "train" and len(argv) > 1:
                model_parser(argv[1], load_trainer(argv[1])()).parse_args(args.options)


def test_run_help_lists_the_scene_sources():
    from haisor_bench.generators import GENERATORS

    result = run_cli("run", "--help")
    listed = result.stdout.split("scene sources (--gen):")[1]
    assert [line.split()[0] for line in listed.strip().splitlines()] == list(GENERATORS)
