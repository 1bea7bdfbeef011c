
import numpy as np
import pytest

from dogbot.config import SelectionConfig, load_config
from dogbot.evolve import checkpoint
from dogbot.evolve.loop import Evolution
from dogbot.evolve.novelty import NoveltyArchive, novelty_order, novelty_scores
from dogbot.evolve.pool import LocalPool
from dogbot.experiment import Experiment

from .conftest import write_config


def test_novelty_is_mean_distance_to_k_nearest_others_and_archive():
    points = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0]])
    archive = np.array([[10.0, 0.0]])
    scores = novelty_scores(points, archive, k=2)
    # (0,0): neighbours at 3 and 4; (3,0): 3 and 5; (0,4): 4 and 5.
    assert scores.tolist() == pytest.approx([3.5, 4.0, 4.5])
    # k larger than the others available: all of them.
    assert novelty_scores(points, np.empty((0, 2)), k=15).tolist() == pytest.approx([3.5, 4.0, 4.5])


@pytest.mark.parametrize("dimensions", [2, 6])  # one maze, three mazes
def test_novelty_scores_are_those_of_numpy_norms_bit_for_bit(dimensions):
    """Checkpointed archives and thresholds came from these numbers: a run resumed
    on this code continues exactly as it would have."""
    rng = np.random.default_rng(dimensions)
    points, archive = rng.normal(100, 60, (80, dimensions)), rng.normal(100, 60, (40, dimensions))
    others = np.vstack([points, archive])
    distances = np.linalg.norm(points[:, None, :] - others[None, :, :], axis=2)
    distances[np.arange(80), np.arange(80)] = np.inf
    expected = np.partition(distances, 4, axis=1)[:, :5].mean(axis=1)
    assert np.array_equal(novelty_scores(points, archive, 5), expected)


def test_archive_admits_above_threshold_and_threshold_adapts():
    selection = SelectionConfig(method="novelty", k=1, archive_threshold=2.5, archive_max_additions=1)
    archive = NoveltyArchive(2.5)
    # Novelties (k=1): 1, 1, 9 - only the far point passes 2.5.
    order, novelty = novelty_order([[0, 0], [1, 0], [10, 0]], [5.0, 6.0, 7.0], archive, selection)
    assert archive.points == [[10.0, 0.0]] and archive.threshold == 2.5
    assert order[0] == 2
    # Nobody novel enough: the threshold falls by 5 %.
    lowered = NoveltyArchive(100.0)
    novelty_order([[0, 0], [0.5, 0]], [0.0, 0.0], lowered, selection)
    assert lowered.threshold == pytest.approx(95.0)
    # Too many at once: it rises by 20 %.
    crowded = NoveltyArchive(0.1)
    novelty_order([[0, 0], [5, 0], [20, 0]], [0.0] * 3, crowded, selection)
    assert len(crowded.points) == 3 and crowded.threshold == pytest.approx(0.12)


def test_novelty_weight_blends_fitness_and_novelty_ranks():
    behaviours = [[0, 0], [1, 0], [50, 0]]
    fitness = [100.0, 50.0, 0.0]
    pure = SelectionConfig(method="novelty", k=1, novelty_weight=1.0)
    objective = SelectionConfig(method="novelty", k=1, novelty_weight=0.0)
    assert novelty_order(behaviours, fitness, NoveltyArchive(1e9), pure)[0][0] == 2
    assert novelty_order(behaviours, fitness, NoveltyArchive(1e9), objective)[0] == [0, 1, 2]


def test_novelty_run_resumes_exactly_from_its_checkpoint(tmp_path):
    path = write_config(tmp_path, selection={"method": "novelty", "k": 5}, evolution__stop_on_success=False)
    config = load_config(path)
    experiment = Experiment.from_config(config)
    evolution = Evolution(experiment, LocalPool(experiment, 1))
    whole = evolution.initial_state()
    for _ in range(4):
        evolution.step(whole)
    cut = evolution.initial_state()
    for _ in range(2):
        evolution.step(cut)
    checkpoint.save(tmp_path / "cp.json", cut)
    resumed = checkpoint.load(tmp_path / "cp.json")
    for _ in range(2):
        evolution.step(resumed)
    strip = lambda log: [{k: v for k, v in row.items() if k != "elapsed_s"} for row in log]
    assert strip(resumed.log) == strip(whole.log)
    assert resumed.novelty == whole.novelty and resumed.population == whole.population
    assert whole.log[-1]["archive"] > 0
