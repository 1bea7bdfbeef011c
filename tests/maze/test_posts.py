"""Posts in generated mazes: each through cell may hold one, across the corridor off a side wall,
with room to spin past it; they add to a layout without changing it, and the same seed gives
the same posts."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import load_config
from dogbot.errors import ConfigError
from dogbot.maze.freespace import reachable
from dogbot.maze.generate import SPIN_RADIUS, WALL_THICKNESS, MazeParameters, generate
from dogbot.maze.loader import load_maze
from dogbot.maze.posts import through_cells
from dogbot.resources import resolve_config

from ..evolve.test_family import FAMILY, family_config

SIZES = [(3, 3), (4, 4), (5, 3), (2, 6)]


def _posts(parameters: MazeParameters) -> list:
    bare = generate(MazeParameters(parameters.seed, parameters.cols, parameters.rows, parameters.cell))
    made = generate(parameters)
    assert made.walls[: len(bare.walls)] == bare.walls and made.plan == bare.plan  # posts only add
    return list(made.walls[len(bare.walls):])


@pytest.mark.parametrize("cols, rows", SIZES)
def test_every_through_cell_holds_one_post_off_a_side_wall_with_room_to_spin_past(cols, rows):
    cell, offset, length = 70.0, 10.0, 10.0
    half = WALL_THICKNESS / 2
    for seed in range(30):
        parameters = MazeParameters(seed, cols, rows, cell, posts=1.0, post_offset=offset, post_length=length)
        posts = _posts(parameters)
        plan = generate(parameters).plan
        cells = through_cells(plan)
        assert len(posts) == len(cells)
        for ((x, y), east_west, walled), post in zip(cells, posts):
            assert (x, y) not in (plan.start, plan.goal)
            x1, y1, x2, y2 = post
            along, (a, b) = ((x1, (y1, y2)) if east_west else (y1, (x1, x2)))
            assert (x1 == x2) == east_west and along == ((x if east_west else y) + 0.5) * cell  # across, at the middle
            low_face, high_face = (c * cell + s * half for c, s in (((y if east_west else x), 1), ((y if east_west else x) + 1, -1)))
            if abs(a - low_face) == pytest.approx(offset):
                assert walled[0] and b - a == pytest.approx(length)
                room = high_face - b
            else:
                assert walled[1] and a - high_face == pytest.approx(-offset) and a - b == pytest.approx(length)
                room = b - low_face
            assert room >= 2 * SPIN_RADIUS


def test_the_share_is_the_chance_of_a_post_and_the_side_is_drawn():
    half_share = [len(_posts(MazeParameters(seed, 4, 4, posts=0.5))) for seed in range(200)]
    cells = [len(through_cells(generate(MazeParameters(seed, 4, 4)).plan)) for seed in range(200)]
    assert 0.4 < sum(half_share) / sum(cells) < 0.6 and sum(cells) > 400
    sides = {tuple(post) for seed in range(200) for post in _posts(MazeParameters(seed, 4, 4, posts=1.0))}
    # Posts stand off both the low and the high wall of corridors running either way.
    assert {(p[0] == p[2], (p[1] if p[0] == p[2] else p[0]) % 70 < 35) for p in sides} == {
        (True, True), (True, False), (False, True), (False, False)}


@pytest.mark.parametrize("cols, rows", SIZES)
def test_a_maze_with_posts_passes_the_loader_and_the_robot_can_spin_all_the_way(tmp_path, cols, rows):
    for seed in range(6):
        made = generate(MazeParameters(seed, cols, rows, posts=1.0))
        path = tmp_path / f"{seed}.yaml"
        path.write_text(made.yaml())
        assert generate(MazeParameters(seed, cols, rows, posts=1.0)).yaml() == made.yaml()  # the same bytes
        loaded = load_maze(path)
        assert loaded == made.maze()
        assert reachable(loaded, clearance=SPIN_RADIUS + loaded.wall_thickness / 2)


def test_no_posts_leaves_the_file_as_it_was_and_says_how_to_make_it_again(tmp_path):
    bare = generate(MazeParameters(17, 4, 4)).yaml()
    assert "post" not in bare
    text = generate(MazeParameters(17, 4, 4, posts=0.5, post_offset=8, post_length=12)).yaml()
    assert "--posts 0.5 --post-offset 8 --post-length 12" in text
    runner = CliRunner()
    made = runner.invoke(main, ["maze", "generate", "--seed", "17", "--cols", "4", "--rows", "4", "--posts", "0.5",
                                "--post-offset", "8", "--post-length", "12"])
    assert made.exit_code == 0 and made.output == text


@pytest.mark.parametrize(
    "options, message",
    [(["--posts", "1.5"], "Error: --posts: must be a share, 0 to 1, got 1.5"),
     (["--posts", "1", "--post-length", "20"],
      "Error: --post-length: a post may reach at most 23.2 cm from its wall in 70 cm cells (the robot must spin "
      "in place beside it), got 10 + 20"),
     (["--post-offset", "0"], "Error: --post-offset: must be more than 0 cm (a post off its wall, not a fin), got 0")],
)
def test_impossible_posts_are_one_line_naming_the_option(options, message):
    result = CliRunner().invoke(main, ["maze", "generate", "--seed", "1", "--cols", "3", "--rows", "3", *options])
    assert result.exit_code == 2 and result.output.strip() == message


def test_a_family_with_posts_draws_mazes_with_posts_and_refuses_posts_too_long(tmp_path):
    config = load_config(family_config(tmp_path, maze={**FAMILY, "posts": 1.0}))
    seed = config.family.train[0]
    assert config.family.maze(seed).walls == generate(config.family.parameters(seed)).maze().walls
    assert _posts(config.family.parameters(seed)) or not through_cells(generate(config.family.parameters(seed)).plan)
    assert "posts in 100% of the through cells" in config.family.describe()
    path = family_config(tmp_path, maze={**FAMILY, "posts": 1.0, "post_length": 30})
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    assert str(caught.value).startswith(f"{path}: maze: post_length: a post may reach at most 23.2 cm")


def test_the_shipped_posts_family_is_the_generalist_with_posts_in_half_the_through_cells_and_no_filter():
    # Its comment says it keeps configs/generalist.yaml's settings but for these keys; a change
    # to one config and not the other would make the README's side-by-side figures disagree.
    posts, bare = load_config(resolve_config("generalist-posts")), load_config(resolve_config("generalist"))
    assert (posts.name, posts.evolution.generations, posts.family.solvable) == ("generalist-posts", 24, None)
    assert posts.family.parameters(7).posts == 0.5 and bare.family.parameters(7).posts == 0
    same = ("gp", "episode", "fitness", "selection", "twin")
    assert all(getattr(posts, key) == getattr(bare, key) for key in same)
    assert posts.evolution.model_copy(update={"generations": 12}) == bare.evolution
    seeds = range(posts.family.train[0], posts.family.train[0] + 60)
    drawn = sum(len(_posts(posts.family.parameters(seed))) for seed in seeds)
    cells = sum(len(through_cells(generate(posts.family.parameters(seed)).plan)) for seed in seeds)
    assert 0.35 < drawn / cells < 0.65
