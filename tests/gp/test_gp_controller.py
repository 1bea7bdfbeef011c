import pickle

import pytest

from dogbot.gp.controller import behaviour_key, controller_for, table_of
from dogbot.gp.loose import LooseController
from dogbot.gp.primitives import make_pset
from dogbot.gp.table import TableController, truth_table
from dogbot.gp.tokens import from_tokens, to_tokens
from dogbot.vocabulary import IDLE, SENSORS, sensor_index, sensors_from_index

STRICT, LOOSE = make_pset("strict"), make_pset("loose")
READ = {name: i for i, name in enumerate(SENSORS)}
NOTHING = (False,) * 6


def reading(*touched):
    return tuple(name in touched for name in SENSORS)


def strict(tokens):
    return from_tokens(tokens, STRICT, 8, "test")


def loose(tokens):
    return from_tokens(tokens, LOOSE, 8, "test")


def controller_of(tree, typing):
    return controller_for(behaviour_key(tree, typing))


def reference(tree, sensors):
    """Walk the tree with the primitive set's own callables (an independent evaluator)."""

    def walk(i):
        node = tree[i]
        if node.arity == 0:
            value = node.name
            return (sensors[READ[value]] if value in READ else value), i + 1
        args, j = [], i + 1
        for _ in range(node.arity):
            value, j = walk(j)
            args.append(value)
        return STRICT.context[node.name](*args), j

    return walk(0)[0]


def test_table_of_a_hand_built_tree():
    table = truth_table(strict(["IF_AND", "SL", "TS1", "BACK", "IF_NOT", "SR", "FORW", "LEFT"]))
    assert len(table) == 64
    assert table[sensor_index(NOTHING)] == "FORW"
    assert table[sensor_index(reading("SL", "TS1"))] == "BACK"
    assert table[sensor_index(reading("SL", "TS1", "SR", "TS4"))] == "BACK"
    assert table[sensor_index(reading("SR"))] == "LEFT"
    assert table[sensor_index(reading("SL", "SR"))] == "LEFT"
    assert table[sensor_index(reading("TS1", "TS3"))] == "FORW"
    assert table.count("BACK") == 16  # SL and TS1 fixed, four free bits
    assert table.count("LEFT") == 24  # SR and not (SL and TS1): 32 - 8


def test_table_matches_an_independent_evaluator(random_trees):
    for tree in random_trees(STRICT, 300, seed=2):
        table = truth_table(tree)
        assert table == tuple(reference(tree, sensors_from_index(i)) for i in range(64))


def test_truth_table_refuses_loose_shapes():
    with pytest.raises(ValueError, match="RIGHT at node 2 is not a sensor"):
        truth_table(loose(["IF_OR", "SL", "RIGHT", "BACK", "TS2"]))
    with pytest.raises(ValueError, match="TS2 at node 0 is not an action"):
        truth_table(loose(["TS2"]))


def test_strict_controller_runs_from_the_table():
    tree = strict(["IF_OR", "TS1", "SL", "BACK", "IF_NOT", "TS4", "RIGHT", "LEFT"])
    controller = controller_of(tree, "strict")
    table = truth_table(tree)
    for i in range(64):
        sensors = sensors_from_index(i)
        assert controller(sensors) == table[i]
        assert controller(list(sensors)) == table[i]
        assert controller(tuple(int(s) for s in sensors)) == table[i]
    controller.reset()
    assert controller(reading("TS4")) == "LEFT"
    with pytest.raises(ValueError, match="expected 6 sensor values, got 5"):
        controller([False] * 5)


def test_strict_controller_pickles_and_hashes_by_table():
    tree = strict(["IF_NOT", "SL", "FORW", "BACK"])
    controller = controller_of(tree, "strict")
    copy = pickle.loads(pickle.dumps(controller))
    assert copy == controller and hash(copy) == hash(controller)
    assert copy(reading("SL")) == "BACK"
    assert TableController(truth_table(tree)) != TableController(("FORW",) * 64)


def test_loose_worked_example_from_the_docstring():
    controller = controller_of(loose(["IF_OR", "SL", "RIGHT", "BACK", "TS2"]), "loose")
    sl = reading("SL")
    steps = [NOTHING, NOTHING, sl, sl, sl]
    assert [controller(s) for s in steps] == ["RIGHT", IDLE, "RIGHT", "BACK", "RIGHT"]
    controller.reset()
    assert [controller(s) for s in steps] == ["RIGHT", IDLE, "RIGHT", "BACK", "RIGHT"]


def test_loose_function_in_a_condition_gives_its_branch_truth():
    tree = loose(["IF_NOT", "IF_OR", "TS1", "TS3", "SL", "SR", "FORW", "LEFT"])
    controller = controller_of(tree, "loose")
    assert controller(reading("TS1")) == "FORW"  # condition is SL: free
    assert controller(reading("TS1", "SL")) == "LEFT"  # condition is SL: touched
    assert controller(reading("SR")) == "LEFT"  # no TS1/TS3: condition is SR
    assert controller(reading("SL")) == "FORW"  # SL is not read when TS1, TS3 are free


def test_loose_first_condition_firing_stops_the_second_from_taking_its_turn():
    tree = loose(["IF_AND", "LEFT", "RIGHT", "FORW", "BACK"])
    controller = controller_of(tree, "loose")
    # LEFT fires (RIGHT not reached); LEFT rests and RIGHT fires; LEFT fires;
    # LEFT rests and RIGHT rests: false and false, so BACK.
    assert [controller(NOTHING) for _ in range(4)] == ["LEFT", "RIGHT", "LEFT", "BACK"]


def test_loose_deviate_action_inside_a_condition_function_fires():
    tree = loose(["IF_NOT", "IF_NOT", "SL", "TS2", "FORW", "LEFT", "RIGHT"])
    controller = controller_of(tree, "loose")
    # SL free: the inner IF_NOT takes TS2 (free, false), so the outer goes LEFT.
    assert controller(NOTHING) == "LEFT"
    # SL touched: the inner takes FORW, a deviate action: it fires, then rests (false).
    assert [controller(reading("SL")) for _ in range(3)] == ["FORW", "LEFT", "FORW"]


def test_loose_sensor_in_action_position_does_nothing():
    controller = controller_of(loose(["SL"]), "loose")
    assert {controller(sensors_from_index(i)) for i in range(64)} == {IDLE}


def test_loose_controller_pickles_its_turns():
    controller = controller_of(loose(["IF_OR", "SL", "RIGHT", "BACK", "TS2"]), "loose")
    assert controller(NOTHING) == "RIGHT"
    copy = pickle.loads(pickle.dumps(controller))
    assert copy(NOTHING) == IDLE and controller(NOTHING) == IDLE


def test_loose_semantics_agree_with_strict_on_strict_programs(random_trees):
    for tree in random_trees(STRICT, 300, seed=9):
        loose_tree = loose(to_tokens(tree))
        assert LooseController(to_tokens(tree)).stateless
        assert table_of(loose_tree, "loose") == truth_table(tree)


def test_table_of_is_none_for_stateful_loose_programs():
    assert table_of(loose(["IF_OR", "SL", "RIGHT", "BACK", "TS2"]), "loose") is None
    table = table_of(loose(["IF_NOT", "SL", "TS3", "BACK"]), "loose")
    assert table is not None and table[0] == IDLE and table[1] == "BACK"


def test_loose_controller_refuses_malformed_tokens():
    with pytest.raises(ValueError, match="unknown token 'JUMP'"):
        LooseController(["IF_NOT", "SL", "JUMP", "BACK"])
    with pytest.raises(ValueError, match="tokens end before the program is complete"):
        LooseController(["IF_NOT", "SL"])
    with pytest.raises(ValueError, match="tokens do not form exactly one program"):
        LooseController(["FORW", "BACK"])


def test_any_table_is_written_as_the_smallest_strict_program_with_that_table():
    import random as _random

    from dogbot.gp.primitives import make_pset
    from dogbot.gp.table import table_tokens, truth_table
    from dogbot.gp.tokens import from_tokens
    from dogbot.vocabulary import ACTIONS

    rng = _random.Random(0)
    pset = make_pset("strict")
    for _ in range(30):
        table = tuple(rng.choice(ACTIONS) for _ in range(64))
        tree = from_tokens(table_tokens(table), pset, 7, "table")  # 7 levels always suffice
        assert truth_table(tree) == table
    assert table_tokens(("FORW",) * 64) == ["FORW"]
    # SR alone decides: one test, not a tree over all six sensors.
    assert table_tokens(tuple("LEFT" if i & 2 else "FORW" for i in range(64))) == ["IF_NOT", "SR", "FORW", "LEFT"]
