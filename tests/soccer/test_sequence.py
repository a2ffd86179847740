"""demos/sequence.yaml in MuJoCo: walk 5 s, turn 90 deg (by the compass), approach, kick.

The claim: the four steps end by their own conditions, in order, in >= 9 of 10 seeds, with the
true yaw turned by 90 +- 20 deg and the ball kicked away (benchmarks/sequence_trial.py judges
it on ground truth). A push that fells the robot during the walk interrupts the sequence;
after getting up it resumes the walk with exactly the active time it had left. Bad steps of the
robot layer are errors at their line.
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path

import pytest

from benchmarks.sequence_trial import STEPS, sequence_trial
from framework import ConfigError
from framework.build import check_build
from framework.composition import load_composition

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent


def test_demo_does_its_four_steps_in_order_in_nine_of_ten_seeds() -> None:
    results = [sequence_trial(seed) for seed in range(10)]
    assert sum(r["ok"] for r in results) >= 9, results
    for r in results:
        names = [s[0] for s in r["steps"]]
        assert names == list(STEPS)[:len(names)], r  # never out of order
        assert r["steps"][0][1:] == ("done", 0.0, 5.016), r  # 209 ticks of 24 ms, exactly


def test_a_fall_interrupts_the_sequence_and_it_resumes() -> None:
    from framework.sequence import Sequence
    from jupp.run_summary import print_summary
    from sim.session import Session

    s = Session(HERE / "sequence_push.yaml", seed=0, on_error="log")
    rt = s.runtimes[0]
    seq = next(b for ly in rt.layers for b in ly.behaviors if isinstance(b, Sequence))
    s.run(20.0)
    ev = {e.text: e.t_s for e in rt.events if e.source == "jupp/sequence"}
    t_off = ev["sequence interrupted in step 1/4 'walk_forward'"]
    t_on = ev["sequence active again: resume in step 1/4 'walk_forward'"]
    assert 2.5 < t_off < 4.0 and t_on > t_off + 3.0  # fell, got up
    walk = seq.history[0]
    assert (walk.name, walk.outcome) == ("walk_forward", "done")
    # the walk's 5.016 s of active time, the inhibited time not counted
    assert walk.end_s - walk.start_s == pytest.approx(5.016 + (t_on - t_off), abs=1e-9)
    assert [r.name for r in seq.history][:3] == list(STEPS)[:3]
    out = io.StringIO()
    print_summary(s, 1.0, 20.0, out=out)
    line = next(x for x in out.getvalue().splitlines() if "sequence jupp:sequence:" in x)
    assert f"walk_forward 0.00-{walk.end_s:.2f} s, turn_left" in line, line


def _bad(tmp_path: Path, steps: str) -> str:
    path = tmp_path / "bad.yaml"
    path.write_text(textwrap.dedent(f"""\
        extends: {ROOT / 'demos' / 'sequence.yaml'}
        agents:
          jupp:
            behaviors:
              sequence:
                params:
                  steps:
        """) + textwrap.indent(textwrap.dedent(steps), " " * 12))
    with pytest.raises(ConfigError) as e:
        check_build(load_composition(path))
    return str(e.value)


@pytest.mark.parametrize("steps,msg", [
    ("- {name: a, walk: [0.1, 0, 0], release: [kick], for_s: 1}\n",
     "bad.yaml:8: agents.jupp.behaviors.sequence.params.steps[0].name: expected a step with "
     "one action: `walk` or `release`, found both"),
    ("- {name: a, for_s: 1}\n", "steps[0].name: expected a step with one action: `walk` or "
                                "`release`, found neither"),
    ("- {name: a, walk: [0.1, 0, 0], for_s: -2}\n",
     "bad.yaml:8: agents.jupp.behaviors.sequence.params.steps[0].for_s: expected greater "
     "than 0, found int -2"),
    ("- {name: a, jump: 1, for_s: 1}\n", "steps[0].jump: expected one of the keys"),
    ("- {name: a, walk: [0, 0, 0.4], until: {sensor: heading, above: 1}}\n",
     "bad.yaml:8: agents.jupp.behaviors.sequence.params.steps[0].until[0].sensor: expected a "
     "sensor of agent 'jupp'"),
    ("- {name: a, release: [kik], for_s: 1}\n",
     "steps[0].release[0]: expected an enabled behavior of the same agent"),
])
def test_bad_robot_steps_are_errors_at_their_line(tmp_path: Path, steps: str, msg: str) -> None:
    got = _bad(tmp_path, steps)
    assert msg in got, got
