"""motionlab's samplers for OMPL: every sample free (exact check), reuse really reuses, seeds repeat.

Oracle: the disk fleet's exact state check, and a per-disk count of the
coordinates that equal a reference configuration's.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from motionlab import PlanOptions, plan
from motionlab.geometry.errors import InputError, SamplingError
from motionlab.planning.cspace.protocol import full_cspace
from motionlab.planning.ompl import ob
from motionlab.planning.ompl.adapters import FreeSpaceSampler, parked_factors
from motionlab.planning.ompl.options import Reuse
from motionlab.planning.ompl.planners import planner_spec
from motionlab.planning.ompl.compiled_checks import SAMPLED_STATES, CheckBuffers
from motionlab.planning.ompl.spaces import OmplSpace
from motionlab.planning.ompl.state_memory import StateMemory
from motionlab.planning.ompl.termination import Stopper
from motionlab.scenarios.disks.builtin import builtin_scenario
from motionlab.scenarios.disks.families import family_scenario, parse_family_name
from motionlab.scenarios.problems.robot_kinds import cspace_for


def _draws(reuse: Reuse | None, count: int, seed: int = 0, lead: int = 0, scenario_name: str = "big_circle") -> tuple[np.ndarray, np.ndarray, object]:
    family = parse_family_name(scenario_name)
    scenario = family_scenario(*family) if family else builtin_scenario(scenario_name)
    cspace = cspace_for(scenario)
    space = OmplSpace(cspace.topology)
    memory = StateMemory.for_space(space)
    buffers = CheckBuffers(space.dimension)
    references = np.array([scenario.start, scenario.goal])
    sampler = FreeSpaceSampler(space.space, cspace, memory, np.random.default_rng(seed), buffers, Stopper(), references, reuse, lead=lead)
    handle = ob.State(space.space)
    rows = []
    for _ in range(count):
        sampler.sampleUniform(handle())
        rows.append(memory.to_array(handle()))
    assert buffers.counts[SAMPLED_STATES] >= count
    return np.array(rows), references, cspace


@pytest.mark.parametrize("reuse", [None, Reuse(), Reuse(keep=0.25, local=0.5, scale=0.1), Reuse(stations=0.5)])
def test_every_sample_is_collision_free(reuse: Reuse | None) -> None:
    draws, _, cspace = _draws(reuse, 600)
    assert cspace.are_valid(draws).all()
    assert len(np.unique(draws, axis=0)) == len(draws)  # no configuration handed out twice


@pytest.mark.parametrize("reuse", [None, Reuse()])
def test_the_unchecked_lead_comes_first_then_every_sample_is_free(reuse: Reuse | None) -> None:
    draws, _, cspace = _draws(reuse, 300, lead=100)
    lead, rest = draws[:100], draws[100:]
    assert np.all((lead >= cspace.low) & (lead <= cspace.high))
    assert not cspace.are_valid(lead).all()  # unfiltered draws in big_circle's bounds: some hit the circle or another disk
    assert cspace.are_valid(rest).all()


def test_an_unchecked_lead_without_reuse_is_uniform_in_the_bounds() -> None:
    draws, _, cspace = _draws(None, 2000, lead=2000)
    for column in range(draws.shape[1]):  # Kolmogorov-Smirnov against the uniform law on each coordinate's interval
        law = stats.uniform(cspace.low[column], cspace.high[column] - cspace.low[column])
        assert stats.kstest(draws[:, column], law.cdf).pvalue > 1e-3


def test_an_unchecked_lead_with_reuse_is_mixed_from_the_references() -> None:
    draws, references, _ = _draws(Reuse(keep=0.5, local=0.0), 200, lead=200)
    assert 0.1 < _share_kept_from(draws, references) < 0.6


@pytest.mark.parametrize(("scenario_name", "disks"), [("big_circle", 4), ("crossing-open:6@0", 6), ("crossing-open:8@0", 8)])
def test_by_default_a_draw_changes_two_disks_on_average_and_keeps_at_least_half(scenario_name: str, disks: int) -> None:
    # Unchecked lead draws are mixed from the start and goal only and never filtered, so with no local moves a disk
    # sits where a reference has it exactly when it was kept: chance p each, one disk redrawn when all were kept.
    draws, references, _ = _draws(Reuse(local=0.0, stations=0.0), 2000, lead=2000, scenario_name=scenario_name)
    assert draws.shape[1] == 2 * disks
    keep = max(0.5, 1.0 - 2.0 / disks)
    assert abs(_share_kept_from(draws, references) - (keep - keep**disks / disks)) < 0.02


def test_with_nothing_parked_keeps_is_the_given_keep_or_the_rule_for_that_many_factors() -> None:
    none_parked = lambda factors: np.zeros(factors, dtype=bool)  # noqa: E731
    for factors in (1, 2, 3, 4):  # exactly: the draws stages 1-7 tuned
        assert Reuse().keeps(none_parked(factors)).tolist() == [0.5] * factors
    for factors in (6, 8, 12):
        np.testing.assert_allclose(Reuse().keeps(none_parked(factors)), 1.0 - 2.0 / factors, rtol=0.0, atol=1e-15)
    assert Reuse(keep=0.25).keeps(none_parked(8)).tolist() == [0.25] * 8
    with pytest.raises(InputError, match="factors: expected a positive whole number"):
        Reuse().keeps(none_parked(0))


def test_parked_factors_change_parked_times_as_often_and_two_change_on_average() -> None:
    parked = np.array([False, False] + [True] * 6)
    chances = 1.0 - Reuse(parked=0.1).keeps(parked)
    assert chances[0] == chances[1] == 0.5  # capped: at least half of the movers kept
    np.testing.assert_allclose(chances[2:], 2.0 * 0.1 / (2.0 + 0.6))
    np.testing.assert_allclose(1.0 - Reuse(parked=0.25).keeps(np.array([False] * 4 + [True] * 4)), [2 / 5] * 4 + [0.1] * 4)
    assert Reuse(parked=1.0).keeps(parked).tolist() == Reuse().keeps(np.zeros(8, dtype=bool)).tolist()  # all alike
    np.testing.assert_allclose(1.0 - Reuse(keep=0.6, parked=0.5).keeps(parked), [0.4, 0.4] + [0.2] * 6)
    assert Reuse(parked=0.1).keeps(np.ones(3, dtype=bool)).tolist() == [0.5] * 3  # start = goal: nothing to prefer
    with pytest.raises(InputError, match=r"reuse_parked: expected a number in \[0, 1\], got 1.5"):
        Reuse(parked=1.5)


def test_parked_factors_are_the_ones_the_start_and_every_goal_place_alike() -> None:
    columns = np.array([0, 2, 4, 6])
    start = np.array([0.1, 0.1, 0.5, 0.5, 0.9, 0.9])
    goals = np.array([[0.2, 0.1, 0.5, 0.5, 0.9, 0.9], [0.1, 0.1, 0.5, 0.5, 0.9, 0.8]])
    assert parked_factors(np.vstack([start, goals]), columns).tolist() == [False, True, False]
    assert parked_factors(start[None, :], columns).tolist() == [False, False, False]  # no goal: nothing parked


def test_half_the_draws_treat_parked_factors_like_the_others() -> None:
    parked = np.array([False, False] + [True] * 5)
    rows = Reuse(parked=0.1).keep_rows(parked)
    np.testing.assert_array_equal(rows, [Reuse(parked=0.1).keeps(parked), Reuse(parked=1.0).keeps(parked)])
    assert Reuse(parked=1.0).keep_rows(parked).shape == (1, 7)
    assert Reuse(parked=0.1).keep_rows(np.zeros(7, dtype=bool)).shape == (1, 7)  # nothing parked: one row, the old draws


def test_draws_move_the_parked_disks_as_often_as_the_keep_rows_say() -> None:
    # As above: unchecked lead draws, no local moves, so a disk sits where the start (its goal too, if parked) has it
    # exactly when it was kept; a row that kept every disk has one of the two movers redrawn instead.
    draws, references, _ = _draws(Reuse(local=0.0), 4000, lead=4000, scenario_name="crossing-corridor-parked:7@0")
    per_disk = draws.reshape(len(draws), -1, 2)
    kept = np.zeros(per_disk.shape[:2], dtype=bool)
    for reference in references.reshape(len(references), -1, 2):
        kept |= np.all(per_disk == reference, axis=-1)
    movers = np.arange(7) < 2
    expected = np.mean([keeps - np.where(movers, np.prod(keeps) / 2.0, 0.0) for keeps in Reuse().keep_rows(~movers)], axis=0)
    np.testing.assert_allclose(kept.mean(axis=0), expected, atol=0.025)


def _share_kept_from(draws: np.ndarray, references: np.ndarray) -> float:
    """Fraction of the disks of ``draws`` sitting exactly where some reference has that disk."""
    per_disk = draws.reshape(len(draws), -1, 2)
    kept = np.zeros(per_disk.shape[:2], dtype=bool)
    for reference in references.reshape(len(references), -1, 2):
        kept |= np.all(per_disk == reference, axis=-1)
    return float(kept.mean())


def test_reuse_puts_disks_where_references_have_them() -> None:
    draws, references, _ = _draws(Reuse(keep=0.5, local=0.0, scale=0.1), 800)
    assert 0.1 < _share_kept_from(draws, references) < 0.6  # reused from the start or goal (not the later samples counted here) at a real rate
    plain, _, _ = _draws(None, 800)
    assert _share_kept_from(plain, references) == 0.0


def test_anchor_keeps_drawing_from_the_start_and_goal_after_the_pool_fills() -> None:
    # After 1000 draws the pool holds hundreds of samples. Always anchored, draws keep start or goal positions
    # as often as the first draws did (about keep x (1 - 1/disks)); from the pool they do so only through
    # samples that inherited them, which grow rarer.
    anchored, references, _ = _draws(Reuse(keep=0.5, local=0.0, anchor=1.0), 1600)
    pooled, _, _ = _draws(Reuse(keep=0.5, local=0.0, anchor=0.0), 1600)
    first_draws = _share_kept_from(anchored[:200], references)
    assert abs(_share_kept_from(anchored[1000:], references) - first_draws) < 0.05
    assert _share_kept_from(pooled[1000:], references) < 0.5 * first_draws


def _at_references(draws: np.ndarray, references: np.ndarray) -> np.ndarray:
    """(draws, references, disks) booleans: disk k of a draw sits exactly where that reference has disk k."""
    per_disk = draws.reshape(len(draws), 1, -1, 2)
    return np.all(per_disk == references.reshape(1, len(references), -1, 2), axis=-1)


def test_a_station_puts_each_disk_at_its_own_start_or_goal_and_one_anywhere() -> None:
    # Unchecked lead draws are never filtered, so each row is the kernel's draw as it made it.
    draws, references, _ = _draws(Reuse(stations=1.0), 3000, lead=3000, scenario_name="crossing-open:5@0")
    at = _at_references(draws, references)  # (rows, start/goal, disks)
    at_station = at.any(axis=1)
    assert (at_station.sum(axis=1) == 4).all()  # every disk but one at its start or goal; that one is a fresh draw
    movers = np.argmin(at_station, axis=1)
    assert abs(np.bincount(movers, minlength=5) / len(draws) - 0.2).max() < 0.03  # the disk that moves is any of them
    # Each waiting disk picks its start or its goal alone: a draw mixes them, and disk 0 at its goal says nothing of disk 1.
    waiting = (movers != 0) & (movers != 1)
    at_goal = at[waiting, 1, :2]
    assert abs(at_goal.mean() - 0.5) < 0.04
    assert abs(np.mean(at_goal[:, 0] & ~at_goal[:, 1]) - 0.25) < 0.04
    assert abs(np.mean(at_goal[:, 0] & at_goal[:, 1]) - 0.25) < 0.04


def _one_moved(draws: np.ndarray, references: np.ndarray) -> float:
    """Share of draws with every disk but one where the start or the goal has it."""
    return float(np.mean(_at_references(draws, references).any(axis=1).sum(axis=1) == draws.shape[1] // 2 - 1))


def _mixed_one_moved(disks: int) -> float:
    """The same share among mixed draws without local moves: each disk kept with chance k = max(1/2, 1 - 2/disks)
    from one reference, so all but one kept in disks x k^(disks-1) x (1-k) of them, plus the ones that kept all and
    had one redrawn (k^disks)."""
    keep = max(0.5, 1.0 - 2.0 / disks)
    return disks * keep ** (disks - 1) * (1.0 - keep) + keep**disks


def test_a_share_of_stations_leaves_the_other_draws_as_the_mix_makes_them() -> None:
    stations, references, _ = _draws(Reuse(stations=0.3, local=0.0), 4000, lead=4000, scenario_name="crossing-open:5@0")
    plain, _, _ = _draws(Reuse(stations=0.0, local=0.0), 4000, lead=4000, scenario_name="crossing-open:5@0")
    assert abs(_one_moved(plain, references) - _mixed_one_moved(5)) < 0.025
    assert abs(_one_moved(stations, references) - (0.3 + 0.7 * _mixed_one_moved(5))) < 0.025


@pytest.mark.parametrize(("disks", "share"), [(4, 0.0), (5, 0.5), (6, 0.5)])
def test_by_default_half_the_draws_are_stations_from_five_disks_on(disks: int, share: float) -> None:
    draws, references, _ = _draws(Reuse(local=0.0), 4000, lead=4000, scenario_name=f"crossing-open:{disks}@0")
    assert abs(_one_moved(draws, references) - (share + (1.0 - share) * _mixed_one_moved(disks))) < 0.025


def test_the_station_share_counts_only_the_disks_that_must_move() -> None:
    assert [Reuse().station_share(movers) for movers in (0, 2, 4, 5, 9)] == [0.0, 0.0, 0.0, 0.5, 0.5]
    assert Reuse(stations=0.2).station_share(2) == 0.2 and Reuse(stations=0.0).station_share(9) == 0.0
    with pytest.raises(InputError, match="movers: expected a whole number"):
        Reuse().station_share(-1)
    # Six disks of which four are parked: two must move, so no stations, and at share 0 the kernel draws nothing
    # extra, so the draws are exactly those with stations off.
    default, _, _ = _draws(Reuse(), 500, lead=500, scenario_name="crossing-corridor-parked:6@0")
    off, _, _ = _draws(Reuse(stations=0.0), 500, lead=500, scenario_name="crossing-corridor-parked:6@0")
    on, _, _ = _draws(Reuse(stations=0.5), 500, lead=500, scenario_name="crossing-corridor-parked:6@0")
    np.testing.assert_array_equal(default, off)
    assert not np.array_equal(on, off)


def test_a_station_share_outside_0_to_1_is_refused_naming_the_field() -> None:
    for bad in (-0.1, 1.5, True, "0.5"):
        with pytest.raises(InputError, match=r"reuse_stations: expected a number in \[0, 1\]"):
            Reuse(stations=bad)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="reuse_stations"):
        PlanOptions(reuse_stations=2.0)


def test_local_moves_stay_near_the_reference_they_came_from() -> None:
    draws, references, _ = _draws(Reuse(keep=0.0, local=1.0, scale=0.02), 400)
    nearest = np.min(np.linalg.norm(draws[:, None, :2] - references[None, :, :2], axis=-1), axis=1)
    # disk 0 moved by a Gaussian of 0.02 x its extent (about 0.01) from some reference; uniform draws would be ~0.4 away
    assert np.median(nearest) < 0.1


def test_the_same_seed_draws_the_same_samples() -> None:
    first, _, _ = _draws(Reuse(), 300, seed=5)
    again, _, _ = _draws(Reuse(), 300, seed=5)
    other, _, _ = _draws(Reuse(), 300, seed=6)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)


def test_a_cspace_that_finds_too_few_free_states_gets_uniform_draws_for_the_rest() -> None:
    class Crowded:
        low, high = np.array([0.0, 0.0]), np.array([1.0, 1.0])

        def is_valid(self, q: np.ndarray) -> bool:
            return bool(q[0] < 1e-3)

        def is_motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
            return True

        def sample(self, rng: np.random.Generator) -> np.ndarray:
            return rng.uniform(self.low, self.high)

    full = full_cspace(Crowded())
    with pytest.raises(SamplingError, match="sample_free: found"):
        full.sample_free(np.random.default_rng(0), 256)
    space = OmplSpace(full.topology)
    memory = StateMemory.for_space(space)
    sampler = FreeSpaceSampler(space.space, full, memory, np.random.default_rng(0), CheckBuffers(2), Stopper(), np.zeros((0, 2)))
    handle = ob.State(space.space)
    sampler.sampleUniform(handle())  # no exception: the shortfall is filled with uniform draws
    assert np.all((memory.to_array(handle()) >= 0.0) & (memory.to_array(handle()) <= 1.0))


def test_once_the_clock_has_run_out_the_sampler_stops_asking_the_cspace_for_free_states() -> None:
    scenario = builtin_scenario("big_circle")
    cspace = cspace_for(scenario)
    calls: list[int] = []

    class Counted(type(cspace)):  # type: ignore[misc]
        def sample_free(self, rng: np.random.Generator, count: int) -> np.ndarray:
            calls.append(count)
            return super().sample_free(rng, count)

    counted = Counted(scenario)
    space = OmplSpace(counted.topology)
    memory = StateMemory.for_space(space)
    stopper = Stopper()
    stopper.timed(0.0)  # a solve whose clock has already run out
    sampler = FreeSpaceSampler(space.space, counted, memory, np.random.default_rng(0), CheckBuffers(space.dimension), stopper, np.zeros((0, space.dimension)))
    handle = ob.State(space.space)
    for _ in range(100):  # what one of OMPL's valid-state samplers may ask for between two termination checks
        sampler.sampleUniform(handle())
        assert np.all((memory.to_array(handle()) >= counted.low) & (memory.to_array(handle()) <= counted.high))
    assert calls == []
    assert stopper.error is None


@pytest.mark.parametrize("sampler", ["uniform", "free", "reuse"])
def test_every_sampler_plans_a_verified_path(sampler: str) -> None:
    result = plan(builtin_scenario("narrow_passage"), "rrtconnect", 20.0, options=PlanOptions(sampler=sampler))
    assert result.solved and result.verified
    assert (result.sampled_states > 0) == (sampler != "uniform")


def test_a_planner_fed_only_unchecked_draws_still_returns_a_verified_path() -> None:
    # rrtconnect's own lead is 32 draws; here every draw of a 2 s plan is unchecked, and the planner's checks must keep it collision-free
    assert planner_spec("rrtconnect").unchecked_lead == 32 and planner_spec("prm").unchecked_lead == 0
    result = plan(builtin_scenario("narrow_passage"), "rrtconnect", 20.0, options=PlanOptions(unchecked_lead=1_000_000))
    assert result.solved and result.verified
    assert 0 < result.sampled_states < 1_000_000  # the lead never ran out: no draw was free
