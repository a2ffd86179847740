"""The command line: subcommands from the COMMANDS/BENCHES tables, help on every option."""

from __future__ import annotations

import argparse
import importlib

import pytest

from framework.argtypes import CommandHelpFormatter
from jupp import cli

ENTRIES = [(name, mod, fn) for name, (mod, fn, _) in cli.COMMANDS.items()] + [
    (f"bench {name}", mod, "main") for name, (mod, _) in cli.BENCHES.items()]


class _Parsed(Exception):
    pass


def _parser(monkeypatch, module: str, func: str) -> argparse.ArgumentParser:
    """The parser a subcommand builds, caught at its parse_args (nothing runs)."""
    caught: dict[str, argparse.ArgumentParser] = {}

    def grab(self, args=None, namespace=None):
        caught["p"] = self
        raise _Parsed

    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", grab)
    with pytest.raises(_Parsed):
        getattr(importlib.import_module(module), func)([])
    return caught["p"]


@pytest.mark.parametrize(("name", "module", "func"), ENTRIES, ids=[e[0] for e in ENTRIES])
def test_every_option_has_a_help_text_and_a_default(monkeypatch, name, module, func):
    p = _parser(monkeypatch, module, func)
    assert p.prog == f"jupp {name}"
    assert p.formatter_class is CommandHelpFormatter  # shows every default
    for a in p._actions:
        if isinstance(a, argparse._HelpAction):
            continue
        assert a.help and a.help != argparse.SUPPRESS, f"{name}: {a.dest} has no help"
        if a.option_strings and a.nargs != 0 and a.default is None:
            # nothing to show: the help text must say what happens without the option
            assert "default" in a.help, f"{name}: {a.dest}: say what the default is"


@pytest.mark.parametrize(("name", "module", "func"), ENTRIES, ids=[e[0] for e in ENTRIES])
def test_help_has_no_rest_markup(capsys, name, module, func):
    with pytest.raises(SystemExit) as exc:
        cli.main([*name.split(), "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: jupp {name}")
    assert "``" not in out and ":mod:" not in out and ":func:" not in out


def test_top_level_help_lists_every_command_and_bench_help_every_bench(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    out = capsys.readouterr().out
    assert all(name in out for name in cli.COMMANDS) and "bench" in out and "-q" in out
    with pytest.raises(SystemExit) as exc:
        cli.main(["bench", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert all(f"    {name}" in out for name in cli.BENCHES)
    assert cli.main(["bench"]) == 2  # no benchmark named: the list, and a usage status
    assert "soccer" in capsys.readouterr().out


def test_bench_options_are_the_benchmark_s_own(capsys):
    with pytest.raises(SystemExit):
        cli.main(["bench", "soccer", "--help"])
    out = capsys.readouterr().out
    assert out.startswith("usage: jupp bench soccer")
    assert "--seeds" in out and "(default: 20)" in out


def test_unknown_names_are_usage_errors(capsys):
    for argv in (["nope"], ["bench", "nope"]):
        with pytest.raises(SystemExit) as exc:
            cli.main(argv)
        assert exc.value.code == 2
        assert "invalid choice: 'nope'" in capsys.readouterr().err


def test_version_and_help_command(capsys):
    assert cli.main(["-V"]) == 0
    assert capsys.readouterr().out.startswith("jupp ")
    with pytest.raises(SystemExit):
        cli.main(["help", "check"])
    assert capsys.readouterr().out.startswith("usage: jupp check")


def test_quiet_and_verbose_set_the_verbosity_anywhere(monkeypatch):
    from jupp import progress

    monkeypatch.setenv(progress.VERBOSITY_ENV, "0")  # restored after the test
    assert cli._take_level(["check", "-q", "x.yaml"]) == (["check", "x.yaml"], progress.QUIET)
    assert cli._take_level(["-v", "run", "a", "--", "-q"]) == (["run", "a", "--", "-q"],
                                                               progress.VERBOSE)
    assert cli.main(["-q", "check", "robots/jupp.yaml"]) == 0
    assert progress.verbosity() == progress.QUIET
