"""The rollout runner (framework/rollouts.py): order, determinism, dead workers, Ray."""

from __future__ import annotations

import pytest

from framework.rollouts import Job, JobError, run_jobs

FN = "fw_rollout_jobs:"


def _jobs(n: int) -> list[Job]:
    return [Job(f"s{i}", FN + "draw", {"seed": 100 + i}) for i in range(n)]


def test_same_results_for_one_and_two_workers():
    one = run_jobs(_jobs(5), workers=1)
    two = run_jobs(_jobs(5), workers=2)
    assert one == two
    assert len({tuple(r) for r in one}) == 5  # each job its own seed, results in job order


def test_a_job_that_kills_its_worker_is_retried(tmp_path, capsys):
    jobs = _jobs(3)
    jobs.insert(1, Job("killer", FN + "die_first_time",
                       {"seed": 7, "marker": str(tmp_path / "m")}))
    out = run_jobs(jobs, workers=2, retries=1)
    assert out[1] == run_jobs([Job("x", FN + "draw", {"seed": 7})], workers=1)[0]
    assert out[0] == run_jobs(_jobs(1), workers=1)[0]
    assert "worker died" in capsys.readouterr().err


def test_a_worker_that_keeps_dying_is_reported_with_its_key():
    jobs = [*_jobs(2), Job("doomed", FN + "always_die", {})]
    with pytest.raises(JobError, match=r"doomed.*died 2 times"):
        run_jobs(jobs, workers=2, retries=1)


@pytest.mark.parametrize("workers", [1, 2])
def test_an_exception_in_a_job_is_reported_with_its_key(workers):
    jobs = [*_jobs(2), Job("bad-one", FN + "fail", {"seed": 3})]
    with pytest.raises(JobError, match=r"bad-one.*ValueError: bad seed 3") as e:
        run_jobs(jobs, workers=workers)
    assert e.value.key == "bad-one"


def test_duplicate_keys_are_refused():
    with pytest.raises(ValueError, match="unique"):
        run_jobs([Job("a", FN + "draw", {"seed": 1})] * 2)


@pytest.mark.ray
def test_ray_local_gives_the_same_results():
    pytest.importorskip("ray")
    import ray

    try:
        out = run_jobs(_jobs(3), workers=2, ray_address="local")
        assert out == run_jobs(_jobs(3), workers=1)
        with pytest.raises(JobError, match="bad-one"):
            run_jobs([Job("bad-one", FN + "fail", {"seed": 3})], ray_address="local")
    finally:
        ray.shutdown()


@pytest.mark.ray
def test_ray_retries_a_job_whose_worker_died(tmp_path):
    pytest.importorskip("ray")
    import ray

    try:
        jobs = _jobs(3)
        jobs.insert(1, Job("killer", FN + "die_first_time",
                           {"seed": 7, "marker": str(tmp_path / "m")}))
        out = run_jobs(jobs, workers=2, ray_address="local", retries=1)
        assert (tmp_path / "m").exists()  # it did die once
        assert out == run_jobs(jobs, workers=1)
        with pytest.raises(JobError, match="doomed"):
            run_jobs([*_jobs(2), Job("doomed", FN + "always_die", {})], workers=2,
                     ray_address="local", retries=1)
        assert len(run_jobs(_jobs(4), workers=2, ray_address="local")) == 4  # and goes on
    finally:
        ray.shutdown()


def test_bench_rollouts_measures_both_worker_counts():
    from benchmarks.rollouts import measure

    row = measure(2, 0.3, ray=False)
    assert row["same_results"] and row["per_hour_1"] > 0 and row["per_hour_2"] > 0
    assert row["job_cpu_s_1"] > 0 and row["job_cpu_s_2"] > 0
    # two worker processes start and import MuJoCo and the robot code: the runner's CPU time
    assert row["runner_split_s_2"]["workers"] > 0 and row["runner_split_s_2"]["runtime"] == 0
