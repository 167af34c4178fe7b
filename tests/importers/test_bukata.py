"""``robocell import bukata``: the Bukata et al. XML datasets converted into cells.

The fixtures in tests/fixtures/bukata/ are small files written for these tests; the real Škoda
instances (GPL) are read from ../shared/data/bukata/ when it is there and skipped otherwise.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import InputError, dump_cell, load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.cli.import_ import import_app
from robocell_cli.importers import import_bukata
from robocell_cli.importers.bukata import cells_from_xml, parse_xml, safe_name
from robocell_cli.io import write_atomic
from robocell_cli.milp.result import SolveStatus
from robocell_cli.solve.optimise import optimise_energy
from tests.conftest import SHARED_DATA, requires_shared_data

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "bukata"
DATA = SHARED_DATA / "bukata"
SKODA = ["SkodaRoboticCell-MotorsOnly", "SkodaRoboticCell-PowerSavingModes"]

needs_data = requires_shared_data(*(f"bukata/{name}.xml" for name in SKODA))


def minimal_text() -> str:
    """The small valid base that the malformed fixtures (invalid-*.xml) vary."""
    return (FIXTURES / "minimal.xml").read_text()


# -- the mapping -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def two_robots() -> Cell:
    (cell,) = import_bukata(FIXTURES / "two-robots.xml")
    return cell


def test_cell_level_keys(two_robots: Cell) -> None:
    assert two_robots.name == "two-robots"
    assert two_robots.cycle_time == 20.0
    assert two_robots.cycles == "free"
    assert two_robots.description.startswith(
        "Test dataset - A welder and a handler - Welding station - One weld per cycle."
    )
    assert "two-robots.xml" in two_robots.description
    assert [r.name for r in two_robots.robots] == ["welder", "handler"]


def test_vertex_order_starts_after_last_in_cycle(two_robots: Cell) -> None:
    welder, handler = two_robots.robots
    assert [v.name for v in welder.vertices] == ["welder-a2", "welder-a3"]
    # the handler's XML lists movement 13 first; the order follows the points
    assert [v.name for v in handler.vertices] == ["handler-a12", "handler-a13"]
    # each robot's last vertex ends at its last_in_cycle static activity
    assert welder.vertices[-1].operations[-1].name == "Waiting position (aid 1)"
    assert handler.vertices[-1].operations[-1].name == "Home (aid 11)"


def test_dynamic_then_static_become_one_vertex(two_robots: Cell) -> None:
    weld = two_robots.find_vertex("welder-a2")
    assert [(op.name, op.point) for op in weld.operations] == [
        ("Move to the seam (aid 2)", None),
        ("Weld the seam (aid 0)", "0"),
    ]
    assert weld.movement is not None
    assert (weld.movement.min, weld.movement.max) == (2.0, 10.0)
    assert weld.energy_profile == {-1: 100.0, 0: -5.5, 1: 50.0}
    assert (weld.post_wait, weld.max_stay, weld.prior_wait) == (5.0, 5.0, False)
    back = two_robots.find_vertex("welder-a3")
    assert [op.name for op in back.operations] == ["back (aid 3)", "Waiting position (aid 1)"]
    assert (back.post_wait, back.max_stay) == (0.5, 40.0)
    unnamed = two_robots.find_vertex("handler-a12")
    assert unnamed.operations[0].name == "dynamic activity (aid 12)"


def test_wait_powers(two_robots: Cell) -> None:
    weld, back = two_robots.robots[0].vertices
    assert weld.wait_power is not None and back.wait_power is not None
    # the waiting position gives no pid-0 power: pid 0's expected-input-power applies
    assert (weld.wait_power.before, weld.wait_power.after) == (600.0, 1000.0)
    assert (back.wait_power.before, back.wait_power.after) == (1000.0, 600.0)
    pick, home = two_robots.robots[1].vertices
    assert pick.wait_power is not None and home.wait_power is not None
    assert (pick.wait_power.before, pick.wait_power.after) == (700.0, 800.0)


def test_idle_modes_and_powers(two_robots: Cell) -> None:
    welder, handler = two_robots.robots
    assert [(m.name, m.min_idle, m.power) for m in welder.idle_modes] == [
        ("pid1-brakes", 2.0, 250.0),
        ("pid2", 25.0, 180.0),
    ]
    weld, back = welder.vertices
    assert weld.idle_power == {"pid1-brakes": None, "pid2": None}  # 10000 W: forbidden
    assert back.idle_power == {"pid1-brakes": 300.0}  # pid2 keeps its default
    assert handler.idle_modes == []
    assert all(v.idle_power is None for v in handler.vertices)


def test_time_lags_become_typed_links(two_robots: Cell) -> None:
    links = [(k.from_, k.to, k.type, k.offset, k.height) for k in two_robots.links]
    assert links == [
        ("welder-a2", "handler-a12", "end_to_end", 1.0, 0),  # static 0 -> static 10
        ("handler-a13", "welder-a2", "start_to_start", 0.5, 1),  # dynamic -> dynamic
        ("welder-a3", "handler-a13", "start_to_end", 2.0, 0),  # dynamic 3 -> static 11
        ("welder-a3", "handler-a12", "end_to_start", 0.0, 1),  # static 1 -> dynamic 12
    ]


def test_collision_pairs_become_zones(two_robots: Cell) -> None:
    zones = [tuple((p.vertex, p.phase) for p in z.between) for z in two_robots.collision_zones]
    assert zones == [
        (("welder-a3", "W"), ("handler-a12", "M")),
        (("welder-a2", "M"), ("handler-a13", "M")),
    ]


def test_several_instances_and_names() -> None:
    first, second = import_bukata(FIXTURES / "two-instances.xml")
    assert (first.name, second.name) == ("two-instances-1", "two-instances-2")
    assert first.robots[0].name == "robot1"  # no <name>
    assert second.robots[0].name == "r 2_b"  # "r 2/b" made a valid name
    assert first.robots[0].vertices[0].max_stay == 1000.0  # 1e3
    assert second.description.startswith("Second.")
    assert safe_name("  ", "x") == "x"
    assert safe_name("-a", "x") == "_-a"


def test_mode_forbidden_by_default_is_null_where_not_given() -> None:
    text = minimal_text().replace(
        "          </power-mode>\n",
        '          </power-mode>\n          <power-mode pid="3">\n'
        "            <minimal-idle-time>4</minimal-idle-time>\n"
        "            <expected-input-power>10000</expected-input-power>\n"
        "          </power-mode>\n",
        1,
    )
    (cell,) = cells_from_xml(text.encode(), "x.xml", "x")
    assert cell.robots[0].idle_modes[0].name == "pid3"
    assert cell.robots[0].vertices[0].idle_power == {"pid3": None}


@pytest.mark.parametrize(
    "path", [FIXTURES / "two-robots.xml", FIXTURES / "two-instances.xml", FIXTURES / "minimal.xml"]
)
def test_round_trip(path: Path, tmp_path: Path) -> None:
    for cell in import_bukata(path):
        target = tmp_path / f"{cell.name}.yaml"
        write_atomic(target, dump_cell(cell))
        assert load_cell(target) == cell


def test_xml_tree_has_lines_and_paths() -> None:
    root = parse_xml((FIXTURES / "two-robots.xml").read_bytes(), "f.xml")
    robot = root.all("instance")[0].all("robots")[0].all("robot")[1]
    assert robot.path == "dataset/instance/robots/robot[2]"
    assert robot.line == 96
    assert robot.first("name") is not None and robot.all("name")[0].text == "handler"


def test_alternative_movements_become_paths() -> None:
    """Two movements of one dynamic activity: one vertex per static activity, two paths."""
    (cell,) = import_bukata(FIXTURES / "alternative-movements.xml")
    vertex = cell.robots[0].vertices[0]
    assert vertex.name == "r1-s0"
    assert [p.name for p in vertex.paths or []] == ["a1m0", "a1m1"]
    assert [p.name for p in vertex.positions or []] == ["lid0"]


# -- errors: one malformed file per problem the importer reports -------------------------

ERRORS: dict[str, tuple[int, str, str]] = {
    # fixture: (line, path below dataset/instance/, part of the message)
    "unreachable-location": (
        9,
        "robots/robot[1]/activities/static-activity",
        "robots[0].vertices[0].positions[1]: no path reaches or leaves position 'lid1' of 'r1-s0'",
    ),
    "bad-boolean": (
        9,
        "robots/robot[1]/activities/static-activity/@last_in_cycle",
        "must be true or false, got 'yes'",
    ),
    "bad-from-aid": (
        19,
        "robots/robot[1]/activities/dynamic-activity/movements/@from_aid",
        "from_aid=3 of dynamic activity 1 disagrees with its from-point 0",
    ),
    "collision-same-robot": (
        87,
        "collision-zones/collision-pair/location",
        "both of robot r1; robocell collision zones pair different robots",
    ),
    "collision-three": (
        86,
        "collision-zones/collision-pair",
        "needs exactly two <location> or <movement> elements, got 3",
    ),
    "collision-unknown-aid": (
        87,
        "collision-zones/collision-pair/location/@aid",
        "aid 9 names no activity",
    ),
    "collision-unknown-lid": (
        87,
        "collision-zones/collision-pair/location/@lid",
        "static activity 0 has no location 3",
    ),
    "collision-unknown-mid": (
        87,
        "collision-zones/collision-pair/movement[1]/@mid",
        "dynamic activity 1 has no movement 2",
    ),
    "collision-wrong-kind": (
        87,
        "collision-zones/collision-pair/location/@aid",
        "aid 1 is a dynamic activity",
    ),
    "compatible-unknown-location": (
        86,
        "inter-robot-operations/operation/spatial-compatibility/compatible-pair/location[2]/@lid",
        "static activity 2 has no location 1",
    ),
    "cycle-time-zero": (85, "production-cycle-time", "must be > 0 s"),
    "degree-out-of-range": (
        26,
        "robots/robot[1]/activities/dynamic-activity/movements/movement/energy-function/"
        "monomial/@degree",
        "degree 7 is outside -6..6",
    ),
    "duplicate-aid": (
        42,
        "robots/robot[2]/activities/static-activity/@aid",
        "aid 0 already used by the activity at line 9",
    ),
    "duplicate-consumption": (
        17,
        "robots/robot[1]/activities/static-activity/locations/location/"
        "location-dependent-power-consumption/consumption[2]/@pid",
        "consumption pid=0 given more than once",
    ),
    "duplicate-degree": (
        27,
        "robots/robot[1]/activities/dynamic-activity/movements/movement/energy-function/"
        "monomial[2]/@degree",
        "monomial of degree 1 given more than once",
    ),
    "duplicate-element": (
        11,
        "robots/robot[1]/activities/static-activity/min-duration[2]",
        "<min-duration> given more than once in <static-activity>",
    ),
    "duplicate-oid": (
        84,
        "inter-robot-operations/operation[2]/@oid",
        "operation oid 0 already used at line 74",
    ),
    "duplicate-point": (
        47,
        "robots/robot[2]/activities/static-activity/locations/location/point",
        "point 0 is already the point of static activity 0",
    ),
    "duplicate-power-mode": (
        37,
        "robots/robot[1]/power-saving-modes/power-mode[2]/@pid",
        "power mode pid 0 defined more than once",
    ),
    "duplicate-robot-name": (
        40,
        "robots/robot[2]/name",
        "robot name 'r1' already used by the robot at line 6",
    ),
    "element-in-text": (
        14,
        "robots/robot[1]/activities/static-activity/locations/location/point/x",
        "unknown element <x> in <point> (it has no child elements)",
    ),
    "forbidden-motors-on": (
        16,
        "robots/robot[1]/activities/static-activity/locations/location/"
        "location-dependent-power-consumption/consumption",
        "motors on (pid 0) is marked forbidden (10000 W) at static activity 0",
    ),
    "idle-mode-without-power": (
        37,
        "robots/robot[1]/power-saving-modes/power-mode[2]",
        "power mode pid 1 of robot r1 has no <expected-input-power>",
    ),
    "link-cycle": (
        4,
        "",
        "imported cell, links: these vertices form a cycle of precedences within one cycle "
        "(height 0) that no cycle time can satisfy: r1-a1 -> r2-a3 -> r1-a1",
    ),
    "missing-attribute": (
        13,
        "robots/robot[1]/activities/static-activity/locations/location",
        "missing attribute 'lid' of <location>",
    ),
    "missing-element": (4, "", "missing element <production-cycle-time> in <instance>"),
    "movement-min-above-max": (
        20,
        "robots/robot[1]/activities/dynamic-activity/movements/movement",
        "dynamic activity 1: min-duration (5 s) exceeds max-duration (4 s)",
    ),
    "movement-zero-duration": (
        20,
        "robots/robot[1]/activities/dynamic-activity/movements/movement",
        "dynamic activity 1: the movement's min-duration must be > 0 s",
    ),
    "negative-duration": (
        10,
        "robots/robot[1]/activities/static-activity/min-duration",
        "<min-duration> must be >= 0, got -1",
    ),
    "negative-height": (
        80,
        "inter-robot-operations/operation/time-compatibility/time-lag/height",
        "time lag 0 -> 2 has height -1; robocell links allow 0..1000",
    ),
    "negative-lag": (
        79,
        "inter-robot-operations/operation/time-compatibility/time-lag/length",
        "time lag 0 -> 2 has a negative length (-1.5 s)",
    ),
    "no-last-in-cycle": (
        6,
        "robots/robot[1]",
        'robot r1 has 0 static activities marked last_in_cycle="true"',
    ),
    "non-integer": (
        14,
        "robots/robot[1]/activities/static-activity/locations/location/point",
        "<point> must be an integer, got '0.5'",
    ),
    "non-numeric": (
        11,
        "robots/robot[1]/activities/static-activity/max-duration",
        "<max-duration> must be a number, got 'five'",
    ),
    "non-numeric-attribute": (
        26,
        "robots/robot[1]/activities/dynamic-activity/movements/movement/energy-function/"
        "monomial/@coeff",
        "attribute 'coeff' of <monomial> must be a number, got '2O'",
    ),
    "not-alternating": (
        18,
        "robots/robot[1]/activities/static-activity[2]",
        "0 dynamic activities leave static activity 4 of robot r1; robocell needs one fixed order",
    ),
    "same-robot-lag": (
        76,
        "inter-robot-operations/operation/time-compatibility/time-lag",
        "time lag 0 -> 1 relates two activities of robot r1; robocell links join different",
    ),
    "several-cycles": (
        40,
        "robots/robot[1]/activities/dynamic-activity[2]",
        "the activities of robot r1 form several cycles; not on the cycle through its "
        "last_in_cycle static activity 0: dynamic activities 5",
    ),
    "static-min-above-max": (
        9,
        "robots/robot[1]/activities/static-activity",
        "static activity 0: min-duration (6 s) exceeds max-duration (5 s)",
    ),
    "static-zero-max": (
        9,
        "robots/robot[1]/activities/static-activity",
        "static activity 0 has max-duration 0 s: robocell's max_stay",
    ),
    "two-last-in-cycle": (
        18,
        "robots/robot[1]/activities/static-activity[2]",
        'robot r1 has 2 static activities marked last_in_cycle="true" (0, 4)',
    ),
    "unknown-attribute": (
        9,
        "robots/robot[1]/activities/static-activity/@last_in_cyle",
        "unknown attribute 'last_in_cyle' of <static-activity> (allowed: aid, last_in_cycle)",
    ),
    "unknown-consumption-pid": (
        16,
        "robots/robot[1]/activities/static-activity/locations/location/"
        "location-dependent-power-consumption/consumption/@pid",
        "consumption pid=5 refers to no power mode of robot r1 (its modes: pid 0)",
    ),
    "unknown-element": (
        11,
        "robots/robot[1]/activities/static-activity/max-duraton",
        "unknown element <max-duraton> in <static-activity> (allowed: <desc>, <locations>, "
        "<max-duration>, <min-duration>, <name>)",
    ),
    "unknown-lag-activity": (
        78,
        "inter-robot-operations/operation/time-compatibility/time-lag/to-activity",
        "time lag 0 -> 9: there is no activity with aid 9",
    ),
    "unknown-motors-on-power": (
        9,
        "robots/robot[1]/activities/static-activity",
        "the motors-on power at static activity 0 of robot r1 is unknown",
    ),
    "unknown-point": (
        21,
        "robots/robot[1]/activities/dynamic-activity/movements/movement/from-point",
        "from-point 7 of dynamic activity 1 is the point of no static activity of robot r1",
    ),
}

DOCUMENT_ERRORS: dict[str, tuple[int, int | None, str, str]] = {
    # fixture: (line, column, path, part of the message); not inside an instance
    "malformed-xml": (10, 30, "", "malformed XML: mismatched tag"),
    "doctype": (3, None, "", "document type declarations (<!DOCTYPE>, <!ENTITY>) are refused"),
    "wrong-root": (3, None, "datasets", "expected the root element <dataset>, got <datasets>"),
}


def test_every_malformed_fixture_is_checked() -> None:
    found = {p.stem.removeprefix("invalid-") for p in FIXTURES.glob("invalid-*.xml")}
    assert found == set(ERRORS) | set(DOCUMENT_ERRORS)


def _only_problem(path: Path) -> tuple[int | None, int | None, str, str]:
    with pytest.raises(InputError) as caught:
        import_bukata(path)
    problems = caught.value.problems
    assert len(problems) == 1, problems
    (problem,) = problems
    assert problem.file == str(path)
    return problem.line, problem.column, problem.path, problem.message


@pytest.mark.parametrize("name", sorted(ERRORS))
def test_malformed_instance(name: str) -> None:
    line, path, message = ERRORS[name]
    got_line, column, got_path, got_message = _only_problem(FIXTURES / f"invalid-{name}.xml")
    assert (got_line, column) == (line, None)
    assert got_path == "dataset/instance" + (f"/{path}" if path else "")
    assert message in got_message


@pytest.mark.parametrize("name", sorted(DOCUMENT_ERRORS))
def test_malformed_document(name: str) -> None:
    line, column, path, message = DOCUMENT_ERRORS[name]
    got_line, got_column, got_path, got_message = _only_problem(FIXTURES / f"invalid-{name}.xml")
    assert (got_line, got_column, got_path) == (line, column, path)
    assert message in got_message


def test_doctype_refused_by_the_parser_too() -> None:
    # in UTF-16 the byte search cannot see it; expat's doctype handler refuses it
    text = '<?xml version="1.0" encoding="UTF-16"?>\n<!DOCTYPE dataset>\n<dataset/>'
    with pytest.raises(InputError, match="document type declarations"):
        cells_from_xml(text.encode("utf-16"), "u.xml")


def test_several_problems_reported_together() -> None:
    text = (
        minimal_text()
        .replace("<max-duration>5</max-duration>", "<max-duration>x</max-duration>", 1)
        .replace("<min-duration>2</min-duration>", "<min-duration>-2</min-duration>", 1)
    )
    with pytest.raises(InputError) as caught:
        cells_from_xml(text.encode(), "two.xml")
    assert [p.line for p in caught.value.problems] == [11, 43]
    assert str(caught.value).splitlines()[0].startswith("two.xml:11: dataset/instance/robots/")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "malformed XML: no element found"),
        ("<dataset/>", "missing element <instance> in <dataset>"),
        ('<dataset color="red"><instance/></dataset>', "unknown attribute 'color' of <dataset>"),
    ],
)
def test_tiny_documents(text: str, message: str) -> None:
    with pytest.raises(InputError, match=message):
        cells_from_xml(text.encode(), "t.xml")


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        import_bukata(tmp_path / "missing.xml")
    with pytest.raises(InputError, match="is a directory"):
        import_bukata(tmp_path)


# -- the real Škoda instances ------------------------------------------------------------


@needs_data
@pytest.mark.parametrize("name", SKODA)
def test_skoda_instances(name: str, tmp_path: Path) -> None:
    (cell,) = import_bukata(DATA / f"{name}.xml")
    assert cell.name == name
    assert cell.cycle_time == 55.84
    assert len(cell.robots) == 6
    assert sum(len(r.vertices) for r in cell.robots) == 23
    assert len(cell.links) == 9
    assert sum(len(r.idle_modes) for r in cell.robots) == 12
    assert cell.collision_zones == []
    assert {k.type for k in cell.links} == {"end_to_end", "start_to_end"}
    assert sorted(k.height for k in cell.links) == [0] * 6 + [1] * 3
    target = tmp_path / "cell.yaml"
    write_atomic(target, dump_cell(cell))
    assert load_cell(target) == cell
    waits = [v for r in cell.robots for v in r.vertices if v.max_stay == 50.0]
    assert len(waits) == 6  # one waiting position per robot, ending its cycle
    assert all(r.vertices[-1].max_stay == 50.0 for r in cell.robots)
    if name.endswith("MotorsOnly"):
        assert all(v.idle_power == {"pid1": None, "pid2": None} for v in waits)
    else:
        assert all(v.idle_power is None for v in waits)


# -- the command -------------------------------------------------------------------------


def _app() -> typer.Typer:
    app = typer.Typer()
    app.add_typer(import_app, name="import")
    return app


runner = CliRunner()


def test_cli_writes_one_file_per_instance(tmp_path: Path) -> None:
    out = tmp_path / "cells"
    result = runner.invoke(
        _app(), ["import", "bukata", str(FIXTURES / "two-instances.xml"), "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == ["two-instances-1.yaml", "two-instances-2.yaml"]
    assert (
        f"wrote {out / 'two-instances-1.yaml'}: cell 'two-instances-1', 1 robot, 1 vertex, 0 links"
        in (result.stdout)
    )
    assert load_cell(out / "two-instances-2.yaml").name == "two-instances-2"


def test_cli_default_out_is_current_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(_app(), ["import", "bukata", str(FIXTURES / "two-robots.xml")])
    assert result.exit_code == 0, result.output
    assert "2 robots, 4 vertices, 4 links, 2 idle modes, 2 collision zones" in result.stdout
    assert load_cell(tmp_path / "two-robots.yaml") == import_bukata(FIXTURES / "two-robots.xml")[0]


def test_cli_reports_located_errors(tmp_path: Path) -> None:
    bad = FIXTURES / "invalid-negative-lag.xml"
    result = runner.invoke(_app(), ["import", "bukata", str(bad), "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {bad}:79: dataset/instance/inter-robot-operations/")
    assert "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []


def test_cli_out_must_be_a_directory(tmp_path: Path) -> None:
    not_dir = tmp_path / "file"
    not_dir.write_text("")
    result = runner.invoke(
        _app(), ["import", "bukata", str(FIXTURES / "minimal.xml"), "--out", str(not_dir)]
    )
    assert result.exit_code == 2
    assert "is not a directory" in result.stderr


# -- the public generated instances with alternatives (GPL, read from ../shared) ---------

GENERATED = DATA / "generator"
needs_generated = requires_shared_data("bukata/generator/cells_40act.xml")


@needs_generated
@pytest.mark.parametrize("stem", ["cells_40act", "cells_64act"])
def test_generated_instances_import_with_alternatives(stem: str) -> None:
    """Every instance imports and validates: 2 robots, a vertex per static activity (6 or
    12), their locations as positions (4 each), movements as paths, the zones on them."""
    cells = import_bukata(GENERATED / f"{stem}.xml")
    assert len(cells) == 10
    statics = 6 if stem == "cells_40act" else 12
    for cell in cells:
        assert [len(r.vertices) for r in cell.robots] == [statics, statics]
        assert all(len(v.positions or []) == 4 for r in cell.robots for v in r.vertices)
        assert all(z.between[0].position or z.between[0].path for z in cell.collision_zones)
        assert len(cell.links) == 2  # the four lags: two distinct leave events
        assert cell.compatible_positions


@needs_generated
def test_generated_instance_optimises_at_its_cycle_time_and_checks() -> None:
    """cells_40act instance 6 (the fastest in docs/benchmarks.md) at its production cycle
    time with every zone: optimal, and the independent checker accepts it on both backends
    with the same energy (1e-6 relative)."""
    cell = import_bukata(GENERATED / "cells_40act.xml")[5]
    graph = build_graph(cell)
    assert cell.cycle_time is not None
    energies = []
    for solver in ("scip", "highs"):
        outcome = optimise_energy(graph, cell.cycle_time, graph.collision_zones, solver=solver)
        assert outcome.status == SolveStatus.OPTIMAL
        assert outcome.check is not None and outcome.check.ok, outcome.check.violations
        assert outcome.check.energy == pytest.approx(outcome.energy.evaluated, rel=1e-9)
        energies.append(outcome.energy.milp)
    assert energies[0] == pytest.approx(energies[1], rel=1e-6)


@needs_data
@pytest.mark.parametrize(
    ("name", "milp_j"),
    [("SkodaRoboticCell-MotorsOnly", 400_232.0), ("SkodaRoboticCell-PowerSavingModes", 390_579.0)],
)
def test_skoda_energies_unchanged_by_alternatives(name: str, milp_j: float) -> None:
    """The energy-optimal MILP energy at 55.84 s is what docs/bukata-format.md recorded
    before alternatives existed (rounded there to 1 J, hence the 1 J tolerance)."""
    (cell,) = import_bukata(DATA / f"{name}.xml")
    graph = build_graph(cell)
    assert not graph.has_alternatives
    outcome = optimise_energy(graph, 55.84, (), solver="highs")
    assert outcome.check is not None and outcome.check.ok
    assert outcome.energy.milp == pytest.approx(milp_j, abs=1.0)


@pytest.mark.parametrize("suffix", [".xz", ".gz", ".bz2"])
def test_a_compressed_dataset_is_read_as_the_plain_one(suffix: str, tmp_path: Path) -> None:
    """The field ships its datasets as ``.xml.xz``: xz, gzip and bzip2 files are
    decompressed (told by their first bytes) and give the same cells as the plain file,
    named without ``.xml`` and the suffix."""
    import bz2
    import gzip
    import lzma

    compress = {".xz": lzma.compress, ".gz": gzip.compress, ".bz2": bz2.compress}[suffix]
    plain = FIXTURES / "two-instances.xml"
    packed = tmp_path / f"two-instances.xml{suffix}"
    packed.write_bytes(compress(plain.read_bytes()))
    cells = import_bukata(packed)
    # the same cells but for the description, which names the file read
    assert [c.model_copy(update={"description": ""}) for c in cells] == [
        c.model_copy(update={"description": ""}) for c in import_bukata(plain)
    ]
    assert [c.name for c in cells] == ["two-instances-1", "two-instances-2"]
    assert f"two-instances.xml{suffix}" in cells[0].description


def test_compressed_content_over_the_input_limit_is_refused(tmp_path: Path) -> None:
    """A small xz file whose content is over the limit (a 'bomb') is refused once the
    limit is passed, not expanded whole."""
    import lzma

    from robocell_cli.io import InputTooLargeError, input_limit

    bomb = tmp_path / "bomb.xml.xz"
    bomb.write_bytes(lzma.compress(b" " * 5_000_000))
    assert bomb.stat().st_size < 10_000
    with input_limit(1_000_000), pytest.raises(InputTooLargeError, match="xz content"):
        import_bukata(bomb)


def test_a_corrupt_compressed_file_is_a_located_error(tmp_path: Path) -> None:
    broken = tmp_path / "broken.xml.xz"
    broken.write_bytes(b"\xfd7zXZ\x00" + b"\x00" * 40)
    with pytest.raises(InputError, match=r"cannot decompress \(xz\)"):
        import_bukata(broken)
